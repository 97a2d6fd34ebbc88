// SPDX-License-Identifier: MIT

#include "meshlab_tiling.h"

#include <vtile/c_api.hpp> // vtile::ResultPtr, fetch, Progress, no_tile_color

#include <QFileInfo>

#include <algorithm>
#include <cstring>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <vector>

#ifdef OM_VERSION
#error "the MeshLab plugin must not depend on OpenMesh (vtile/c_api.hpp is all it needs)"
#endif

namespace vtile_meshlab {
namespace {

// Progress: vtile's own stages fill 0-90 %, writing into MeshLab the rest.
constexpr int kTilingPercent = 90;

/// Forwards vtile's progress to MeshLab's callback, as a percentage and
/// only when it changes (vtile::Progress keeps it from unwinding through
/// the C API).
struct ProgressToMeshLab
{
	vcg::CallBackPos *cb = nullptr;
	int lastPercent = -1;
	std::string lastStage;
	std::string message;

	void report(int percent, const char *stage)
	{
		if (cb == nullptr || (percent == lastPercent && lastStage == stage))
			return;
		lastPercent = percent;
		lastStage = stage;
		message = "Voronoi tiling: " + lastStage;
		cb(percent, message.c_str());
	}

	void operator()(float fraction, const char *stage)
	{
		const float f = std::min(1.0f, std::max(0.0f, fraction));
		report(int(f * kTilingPercent), stage);
	}
};

/// vt_last_error() without the leading "vt_tile: " (the user did not call
/// it) and, when `dropInvalidMesh`, without "invalid mesh: ".
QString lastError(bool dropInvalidMesh = false)
{
	QString e = QString::fromUtf8(vt_last_error());
	for (const char *who : {"vt_tile: ", "vt_remesh_new: "})
		if (e.startsWith(who))
			e.remove(0, int(strlen(who)));
	if (dropInvalidMesh && e.startsWith("invalid mesh: "))
		e.remove(0, int(strlen("invalid mesh: ")));
	return e;
}

/// The message for a failed vt_tile: the problem in vtile's words (which
/// name the offending element), what the filter needs, and for a bad mesh
/// which of MeshLab's own filters repair it.
QString tileFailure(vt_status status, vt_method method, const QString &filter)
{
	const QString bad = "The mesh cannot be tiled: " + lastError(true) + ". ";
	const QString manifold =
		filter + " needs a manifold triangle mesh (every edge in at most "
		"two triangles, the triangles around each vertex forming one fan), without "
		"duplicate or degenerate triangles. ";
	const QString repair =
		"Repair it first with MeshLab's own filters in Filters > Cleaning and Repairing";
	switch (status) {
	case VT_ERR_EMPTY_MESH:
		return bad + filter + " needs a triangle mesh; a point cloud has "
		             "no triangles (Filters > Remeshing has surface reconstructions).";
	case VT_ERR_NON_MANIFOLD_EDGE:
		return bad + manifold + repair + ", for instance " + compat::kRepairNonManifoldEdges +
		       " (Filters > Selection > \"Select non Manifold Edges\" shows them).";
	case VT_ERR_NON_MANIFOLD_VERTEX:
		return bad + manifold + repair +
		       ", for instance \"Repair non Manifold Vertices by splitting\" (Filters > "
		       "Selection > \"Select non Manifold Vertices\" shows them).";
	case VT_ERR_DUPLICATE_TRIANGLE:
		return bad + manifold + repair + ", for instance \"Remove Duplicate Faces\".";
	case VT_ERR_REPEATED_INDEX:
		return bad + manifold + repair + ", for instance \"Remove Zero Area Faces\".";
	case VT_ERR_NON_FINITE_COORDINATE:
		return bad + "Every vertex needs finite coordinates. " + repair + ".";
	case VT_ERR_INDEX_OUT_OF_RANGE:
		return bad + repair + ", for instance \"Remove Unreferenced Vertices\"" +
		       compat::kCompactHint + ".";
	case VT_ERR_INVALID_ARGUMENT:
		return "Invalid parameter: " + lastError() + ".";
	case VT_ERR_UNSUPPORTED:
		return "Not available in this version of vtile: " + lastError() + ".";
	case VT_ERR_METHOD_FAILED:
		return "The face-based method of Eck et al. cannot tile this mesh: " + lastError() +
		       ". This is the failure the vertex-based method was made to avoid: choose "
		       "the vertex-based method.";
	case VT_ERR_INTERNAL:
	case VT_ERR_PANIC:
	case VT_ERR_VERIFICATION_FAILED:
		return "vtile failed with an internal error (a bug: please report it with the "
		       "mesh): " + lastError() + ".";
	default:
		return QString("vtile failed: %1: %2.%3")
			.arg(QString::fromUtf8(vt_status_str(uint32_t(status))), lastError(),
			     method == VT_METHOD_FACE
			         ? " The face-based method of Eck et al. can fail where the "
			           "vertex-based method does not: try the vertex-based method."
			         : "");
	}
}

/// The message for a failed vt_remesh_new.
QString remeshFailure(vt_status status, unsigned level)
{
	switch (status) {
	case VT_ERR_TOO_LARGE:
		return QString("The remesh at Level %1 would not fit in memory: %2 (every level "
		               "multiplies its triangles by 4).")
		    .arg(level)
		    .arg(lastError());
	case VT_ERR_INVALID_ARGUMENT:
		return "Invalid parameter: " + lastError() + ".";
	case VT_ERR_UNSUPPORTED:
		return "The remesh needs the vertex-based tiling: " + lastError() + ".";
	default:
		return QString("vtile failed to remesh (a bug: please report it with the mesh): "
		               "%1: %2.")
		    .arg(QString::fromUtf8(vt_status_str(uint32_t(status))), lastError());
	}
}

/// The remesh, copied out of the C handle.
struct CopiedRemesh
{
	std::vector<double> positions;
	std::vector<uint32_t> indices;
	vt_remesh_measures measures{};
};

/// Runs vt_remesh_new on `r` at `level` and copies its outputs into `c`; false
/// with `error` set on failure.
bool remesh(const vt_result *r, unsigned level, CopiedRemesh &c, QString &error)
{
	vt_remesh_options ro = vt_remesh_options_default();
	ro.level = level;
	vt_remesh *raw = nullptr;
	const vt_status status = vt_remesh_new(r, &ro, &raw);
	const vtile::RemeshPtr rm(raw);
	if (status != VT_OK) {
		error = remeshFailure(status, level);
		return false;
	}
	c.positions.resize(3 * vt_remesh_vertex_count(rm.get()));
	c.indices.resize(3 * vt_remesh_triangle_count(rm.get()));
	if (vt_remesh_positions(rm.get(), c.positions.data(), c.positions.size()) != VT_OK ||
	    vt_remesh_indices(rm.get(), c.indices.data(), c.indices.size()) != VT_OK ||
	    vt_remesh_get_measures(rm.get(), &c.measures) != VT_OK) {
		error = QString("vtile failed to return its remesh (a bug): %1").arg(lastError());
		return false;
	}
	return true;
}

/// The tiling, copied out of the C result before the document is touched.
struct Copied
{
	size_t tiles = 0;
	std::vector<uint32_t> vertexTile;
	std::vector<uint8_t> colors;
	std::vector<double> retriPositions;
	std::vector<uint32_t> retriIndices;
	std::vector<uint32_t> retriFaceTile;
	std::vector<double> basePositions;
	std::vector<uint32_t> baseIndices;
	std::vector<uint32_t> faceTile;
	vt_run_stats stats{};
};

/// Copies the outputs `opts` asks for out of `r`; false with `error` set if
/// the C API refuses (a bug).
bool copyResult(const vt_result *r, const Options &opts, Copied &c, QString &error)
{
	using vtile::fetch;
	try {
		c.tiles = vt_result_tile_count(r);
		c.vertexTile = fetch<uint32_t>(r, vt_result_vertex_tiles, vt_result_vertex_count(r));
		c.faceTile = fetch<uint32_t>(r, vt_result_face_tiles, vt_result_triangle_count(r));
		c.colors = fetch<uint8_t>(r, vt_result_tile_colors, 3 * c.tiles);
		if (opts.addRetriangulated) {
			const size_t nt = vt_result_retri_triangle_count(r);
			c.retriPositions =
				fetch<double>(r, vt_result_retri_positions, 3 * vt_result_retri_vertex_count(r));
			c.retriIndices = fetch<uint32_t>(r, vt_result_retri_indices, 3 * nt);
			c.retriFaceTile = fetch<uint32_t>(r, vt_result_retri_face_tile, nt);
		}
		if (opts.addBaseMesh) {
			c.basePositions =
				fetch<double>(r, vt_result_base_positions, 3 * vt_result_base_vertex_count(r));
			c.baseIndices =
				fetch<uint32_t>(r, vt_result_base_indices, 3 * vt_result_base_triangle_count(r));
		}
		vtile::check(vt_result_run_stats(r, &c.stats));
	} catch (const vtile::Error &e) {
		error = QString("vtile failed to return its result (a bug): %1").arg(e.what());
		return false;
	}
	return true;
}

vcg::Color4b tileColor(const Copied &c, uint32_t tile)
{
	if (tile >= c.tiles) // no tile (VT_NO_TILE): a vertex in no triangle
		return vcg::Color4b(vtile::no_tile_color[0], vtile::no_tile_color[1],
		                    vtile::no_tile_color[2], 255);
	const uint8_t *rgb = &c.colors[3 * size_t(tile)];
	return vcg::Color4b(rgb[0], rgb[1], rgb[2], 255);
}

/// Fills `m` (empty) with `positions` (x, y, z doubles) and `indices`.
void fillMesh(CMeshO &m, const std::vector<double> &positions, const std::vector<uint32_t> &indices)
{
	const size_t nv = positions.size() / 3, nf = indices.size() / 3;
	vcg::tri::Allocator<CMeshO>::AddVertices(m, nv);
	for (size_t i = 0; i < nv; ++i)
		m.vert[i].P() = Point3m(Scalarm(positions[3 * i]), Scalarm(positions[3 * i + 1]),
		                        Scalarm(positions[3 * i + 2]));
	vcg::tri::Allocator<CMeshO>::AddFaces(m, nf);
	for (size_t f = 0; f < nf; ++f)
		for (int k = 0; k < 3; ++k)
			m.face[f].V(k) = &m.vert[indices[3 * f + size_t(k)]];
}

/// Adds a layer named `label`, filled by `fill`; removes it again if `fill`
/// throws. The current layer is not changed.
template <typename Fill>
MeshModel *addLayer(MeshDocument &md, const MeshModel &input, const QString &label, Fill fill)
{
	MeshModel *layer = md.addNewMesh("", label, false);
	try {
		fill(*layer);
		layer->cm.Tr = input.cm.Tr;
		compat::updateBoxAndNormals(*layer);
	} catch (...) {
		compat::removeLayer(md, layer);
		throw;
	}
	return layer;
}

/// MeshLab's mesh as the C API's arrays: live vertices and faces only,
/// renumbered in order (so they match the indices of the saved mesh).
struct FlatMesh
{
	/// The index in `positions` of each of MeshLab's vertices, kDeleted for
	/// a deleted one.
	std::vector<uint32_t> compact;
	std::vector<float> positions;
	/// Live vertices: positions.size() / 3.
	uint32_t vertexCount = 0;
	std::vector<uint32_t> indices;

	size_t triangleCount() const { return indices.size() / 3; }
};

constexpr uint32_t kDeleted = std::numeric_limits<uint32_t>::max();

/// The live vertices of `m` into `flat`; false with `error` set if there are
/// more than the C API can number.
bool flattenVertices(const CMeshO &m, FlatMesh &flat, QString &error)
{
	flat.compact.assign(m.vert.size(), kDeleted);
	flat.positions.reserve(3 * size_t(std::max(m.vn, 0)));
	for (size_t i = 0; i < m.vert.size(); ++i) {
		const CVertexO &v = m.vert[i];
		if (v.IsD())
			continue;
		if (flat.vertexCount == kDeleted) {
			error = "The mesh has too many vertices for vtile (at most 2^32 - 1).";
			return false;
		}
		flat.compact[i] = flat.vertexCount++;
		flat.positions.push_back(float(v.cP()[0]));
		flat.positions.push_back(float(v.cP()[1]));
		flat.positions.push_back(float(v.cP()[2]));
	}
	return true;
}

/// The live faces of `m` into `flat` (after flattenVertices); false with
/// `error` set if one refers to a deleted or missing vertex.
bool flattenFaces(const CMeshO &m, FlatMesh &flat, QString &error)
{
	flat.indices.reserve(3 * size_t(std::max(m.fn, 0)));
	for (size_t f = 0; f < m.face.size(); ++f) {
		const CFaceO &face = m.face[f];
		if (face.IsD())
			continue;
		for (int k = 0; k < 3; ++k) {
			const CVertexO *v = face.cV(k);
			const size_t vi = v != nullptr ? size_t(vcg::tri::Index(m, v)) : flat.compact.size();
			if (vi >= flat.compact.size() || flat.compact[vi] == kDeleted) {
				error = QString("The mesh is inconsistent: face %1 refers to a deleted or "
				                "missing vertex. %2")
				            .arg(flat.triangleCount())
				            .arg(compat::kInconsistentHint);
				return false;
			}
			flat.indices.push_back(flat.compact[vi]);
		}
	}
	return true;
}

/// Runs vt_tile on `flat`, reporting progress to `toMeshLab`; null with
/// `error` set on failure. Rethrows what MeshLab's callback threw.
vtile::ResultPtr runVtile(const FlatMesh &flat, const Options &opts, ProgressToMeshLab &toMeshLab,
                          QString &error)
{
	vtile::Progress progress(std::ref(toMeshLab));
	vt_result *raw = nullptr;
	const vt_status status = vt_tile(&opts.core, flat.positions.data(), flat.vertexCount, 0,
	                                 flat.indices.data(), flat.indices.size(),
	                                 progress.callback(), progress.userdata(), &raw);
	vtile::ResultPtr result(raw);
	progress.rethrow(); // what MeshLab's callback threw, if it did
	if (status != VT_OK) {
		error = tileFailure(status, opts.core.method, opts.filterName);
		return nullptr;
	}
	return result;
}

/// copyResult, then checks that the tiling is of `flat` and was verified;
/// false with `error` set otherwise.
bool copyVerified(const vt_result *r, const Options &opts, const FlatMesh &flat, Copied &c,
                  QString &error)
{
	if (!copyResult(r, opts, c, error))
		return false;
	if (c.vertexTile.size() != flat.vertexCount) {
		error = "vtile returned a tiling of another mesh (a bug).";
		return false;
	}
	if (!c.stats.verified) {
		vt_result_verify(r, opts.core.cut_ratio);
		error = QString("vtile's verifier rejected the tiling (a bug: please report it "
		                "with the mesh): %1")
		            .arg(QString::fromUtf8(vt_last_error()));
		return false;
	}
	return true;
}

/// Quality of a face or vertex in tile `t`: the tile, or -1 for VT_NO_TILE.
Scalarm tileQuality(const Copied &c, uint32_t t)
{
	return t < c.tiles ? Scalarm(t) : Scalarm(-1);
}

/// The retriangulated layer: face quality = tile, face colour = its colour.
void fillRetriangulated(MeshModel &layer, const Copied &c)
{
	layer.updateDataMask(MeshModel::MM_FACECOLOR | MeshModel::MM_FACEQUALITY);
	fillMesh(layer.cm, c.retriPositions, c.retriIndices);
	for (size_t f = 0; f < c.retriFaceTile.size(); ++f) {
		const uint32_t t = c.retriFaceTile[f];
		layer.cm.face[f].C() = tileColor(c, t);
		layer.cm.face[f].Q() = tileQuality(c, t);
	}
}

/// The Delaunay base mesh layer: vertex quality = tile, vertex colour = its
/// colour.
void fillBaseMesh(MeshModel &layer, const Copied &c)
{
	layer.updateDataMask(MeshModel::MM_VERTCOLOR | MeshModel::MM_VERTQUALITY);
	fillMesh(layer.cm, c.basePositions, c.baseIndices);
	for (size_t t = 0; t < layer.cm.vert.size(); ++t) {
		layer.cm.vert[t].C() = tileColor(c, uint32_t(t));
		layer.cm.vert[t].Q() = Scalarm(t);
	}
}

/// The remesh layer at `level`: face quality = the base triangle (4^level
/// faces each, in order).
void fillRemesh(MeshModel &layer, const CopiedRemesh &remeshed, unsigned level)
{
	layer.updateDataMask(MeshModel::MM_FACEQUALITY);
	fillMesh(layer.cm, remeshed.positions, remeshed.indices);
	size_t perBase = 1;
	for (unsigned j = 0; j < level; ++j)
		perBase *= 4;
	for (size_t f = 0; f < layer.cm.face.size(); ++f)
		layer.cm.face[f].Q() = Scalarm(f / perBase);
}

/// The input's colour and quality: per face for the face-based method (its
/// tiles are sets of faces), per vertex otherwise.
void colorInputMesh(MeshModel &input, const Options &opts, const FlatMesh &flat, const Copied &c)
{
	CMeshO &m = input.cm;
	if (opts.core.method == VT_METHOD_FACE) {
		input.updateDataMask(MeshModel::MM_FACECOLOR | MeshModel::MM_FACEQUALITY);
		size_t live = 0;
		for (size_t f = 0; f < m.face.size(); ++f) {
			if (m.face[f].IsD())
				continue;
			const uint32_t t = c.faceTile[live++];
			m.face[f].C() = tileColor(c, t);
			m.face[f].Q() = tileQuality(c, t);
		}
		return;
	}
	input.updateDataMask(MeshModel::MM_VERTCOLOR | MeshModel::MM_VERTQUALITY);
	for (size_t i = 0; i < m.vert.size(); ++i) {
		if (flat.compact[i] == kDeleted)
			continue;
		const uint32_t t = c.vertexTile[flat.compact[i]];
		m.vert[i].C() = tileColor(c, t);
		m.vert[i].Q() = tileQuality(c, t); // -1: VT_NO_TILE
	}
}

/// Writes into the document: the new layers `opts` asks for and the input's
/// colour and quality. Only allocations can fail here; then the layers
/// added so far are removed again.
void writeResults(MeshDocument &md, MeshModel &input, const Options &opts, const FlatMesh &flat,
                  const Copied &c, const CopiedRemesh &remeshed)
{
	// Layer labels end in .ply: MeshLab shows a label up to its last dot, and
	// offers it as the file name when the layer is exported.
	const QString base = QFileInfo(input.label()).completeBaseName();
	std::vector<MeshModel *> added;
	try {
		added.reserve(3); // so that push_back cannot throw after a layer exists
		if (opts.addRetriangulated)
			added.push_back(addLayer(md, input, base + "_voronoi_tiles.ply",
			                         [&](MeshModel &layer) { fillRetriangulated(layer, c); }));
		if (opts.addBaseMesh)
			added.push_back(addLayer(md, input, base + "_delaunay_base.ply",
			                         [&](MeshModel &layer) { fillBaseMesh(layer, c); }));
		if (opts.remeshLevel > 0)
			added.push_back(addLayer(md, input, base + "_subdivision_remesh.ply",
			                         [&](MeshModel &layer) {
				                         fillRemesh(layer, remeshed, opts.remeshLevel);
			                         }));
		if (opts.colorInput)
			colorInputMesh(input, opts, flat, c);
	} catch (...) {
		for (MeshModel *layer : added)
			compat::removeLayer(md, layer);
		throw;
	}
}

/// The remesh layer's lines for MeshLab's log.
void remeshLog(const Options &opts, const CopiedRemesh &remeshed, QStringList &log)
{
	const vt_remesh_measures &q = remeshed.measures;
	log << QString("Subdivision remesh layer (level %1): %2 vertices, %3 triangles "
	               "(face quality = base triangle)")
	           .arg(opts.remeshLevel)
	           .arg(remeshed.positions.size() / 3)
	           .arg(remeshed.indices.size() / 3);
	log << QString("Remesh: %1 flipped parameter triangles; distance to the input "
	               "(of the bounding-box diagonal) max %2, RMS %3; L2 stretch %4; "
	               "%5 % of triangles with an angle below 10 degrees; %6 ms")
	           .arg(q.flipped)
	           .arg(q.hausdorff, 0, 'g', 3)
	           .arg(q.rms, 0, 'g', 3)
	           .arg(q.l2_stretch, 0, 'g', 4)
	           .arg(100.0 * q.min_angle_below_10, 0, 'f', 1)
	           .arg(q.milliseconds, 0, 'f', 1);
}

/// The lines for MeshLab's log on success: the statistics of the run and of
/// each layer added.
QStringList statisticsLog(const CMeshO &m, const Options &opts, const FlatMesh &flat,
                          const Copied &c, const CopiedRemesh &remeshed)
{
	QStringList log;
	const vt_run_stats &s = c.stats;
	// The filter's name, and which method ran when it was not the paper's.
	const QString who = opts.core.method == VT_METHOD_FACE
	                        ? opts.filterName + ", face-based method (Eck et al.)"
	                        : opts.filterName;
	log << QString("%1: %2 tiles on %3 vertices and %4 triangles "
	               "(%5 components, %6 boundary loops), %7 restarts")
	           .arg(who)
	           .arg(s.tiles)
	           .arg(flat.vertexCount)
	           .arg(flat.triangleCount())
	           .arg(s.components)
	           .arg(s.boundary_loops)
	           .arg(s.restarts);
	const size_t deletedVertices = m.vert.size() - flat.vertexCount,
	             deletedFaces = m.face.size() - flat.triangleCount();
	if (deletedVertices > 0 || deletedFaces > 0)
		log << QString("Skipped %1 deleted vertices and %2 deleted faces of MeshLab's mesh")
		           .arg(deletedVertices)
		           .arg(deletedFaces);
	if (s.unreferenced_vertices > 0)
		log << QString("%1 vertices lie in no triangle: they get no tile "
		               "(quality -1, grey)")
		           .arg(s.unreferenced_vertices);
	if (s.cut_ratio_violations > 0)
		log << QString("%1 (tile, triple point) pairs still fail the cut-ratio condition "
		               "(5)")
		           .arg(s.cut_ratio_violations);
	if (opts.addRetriangulated)
		log << QString("Retriangulated layer: %1 vertices, %2 triangles (face quality = tile)")
		           .arg(c.retriPositions.size() / 3)
		           .arg(c.retriIndices.size() / 3);
	if (opts.addBaseMesh)
		log << QString("Delaunay base mesh layer: %1 vertices, %2 triangles")
		           .arg(c.basePositions.size() / 3)
		           .arg(c.baseIndices.size() / 3);
	if (opts.remeshLevel > 0)
		remeshLog(opts, remeshed, log);
	log << QString("vtile %1, verified; %2 ms")
	           .arg(vt_version())
	           .arg(s.ms_connectivity + s.ms_tiling + s.ms_base_mesh + s.ms_retriangulate, 0,
	                'f', 1);
	return log;
}

Result tileUnchecked(MeshDocument &md, MeshModel &input, const Options &opts, vcg::CallBackPos *cb)
{
	Result res;
	FlatMesh flat;
	if (!flattenVertices(input.cm, flat, res.error) || !flattenFaces(input.cm, flat, res.error))
		return res;

	ProgressToMeshLab toMeshLab;
	toMeshLab.cb = cb;
	toMeshLab.report(0, "starting");
	vtile::ResultPtr result = runVtile(flat, opts, toMeshLab, res.error);
	if (!result)
		return res;
	Copied c;
	CopiedRemesh remeshed;
	if (!copyVerified(result.get(), opts, flat, c, res.error) ||
	    (opts.remeshLevel > 0 && !remesh(result.get(), opts.remeshLevel, remeshed, res.error)))
		return res;
	result.reset();

	toMeshLab.report(kTilingPercent + 1, "writing the results");
	writeResults(md, input, opts, flat, c, remeshed);
	res.log = statisticsLog(input.cm, opts, flat, c, remeshed);
	if (cb != nullptr)
		cb(100, "Voronoi tiling: finished");
	res.ok = true;
	return res;
}
} // namespace

Result tile(MeshDocument &md, MeshModel &input, const Options &opts, vcg::CallBackPos *cb)
{
	try {
		return tileUnchecked(md, input, opts, cb);
	} catch (const std::bad_alloc &) {
		Result r;
		r.error = "Out of memory while tiling the mesh.";
		return r;
	} catch (const std::exception &e) {
		Result r;
		r.error = QString("Unexpected error while tiling the mesh: %1").arg(e.what());
		return r;
	} catch (...) {
		Result r;
		r.error = "Unexpected error while tiling the mesh.";
		return r;
	}
}

double floatParameterToDouble(float f)
{
	// QString's conversions use the C locale whatever the user's is.
	for (int digits = 1; digits <= std::numeric_limits<float>::max_digits10; ++digits) {
		const double d = QString::number(double(f), 'g', digits).toDouble();
		if (float(d) == f)
			return d;
	}
	return double(f);
}

} // namespace vtile_meshlab
