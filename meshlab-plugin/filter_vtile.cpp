// SPDX-License-Identifier: MIT

#include "filter_vtile.h"

#include "meshlab_tiling.h"

#include <exception>

namespace {

// The methods of the Method parameter, in the order of vt_method.
const QStringList kMethods = {"vertex-based", "face-based (Eck et al.)"};

} // namespace

FilterVtilePlugin::FilterVtilePlugin()
{
	typeList.push_back(FP_VORONOI_TILING);
	typeList.push_back(FP_VORONOI_REMESHING);
	for (FilterId tt : types())
		actionList.push_back(new QAction(filterName(tt), this));
}

QString FilterVtilePlugin::pluginName() const
{
	return "FilterVtile";
}

QString FilterVtilePlugin::filterName(FilterId filterId) const
{
	switch (filterId) {
	case FP_VORONOI_TILING:
		return "Vertex-based Voronoi Tiling";
	case FP_VORONOI_REMESHING:
		return "Vertex-based Voronoi Remeshing";
	default:
		assert(0);
		return "";
	}
}

QString FilterVtilePlugin::filterInfo(FilterId filterId) const
{
	switch (filterId) {
	case FP_VORONOI_TILING:
		return QString(
			"Partitions a triangle mesh of any topological type into Voronoi tiles grown "
			"from seed vertices, such that every tile is a disk and the tiles' dual, the "
			"<b>Delaunay base mesh</b>, is a triangulation homeomorphic to the mesh (one "
			"vertex per tile, one triangle per point where three tiles meet).<br>"
			"Seeds are added, and the tiles grown again, until the conditions of the paper "
			"hold: tiles are disks, boundary tiles have boundary seeds, two tiles share at "
			"most one cut and (optionally) adjacent cuts are not too short.<br>"
			"Outputs: the tile of each vertex in its <i>vertex quality</i> (-1 for a vertex "
			"in no triangle) and the tile's colour in its <i>vertex colour</i>; a layer "
			"with the mesh split along the tile borders (face quality = tile, face colour); "
			"a layer with the Delaunay base mesh. The input layer stays the current one.<br>"
			"The mesh must be manifold, without duplicate or degenerate faces; use "
			"Filters &gt; Cleaning and Repairing first if it is not.<br>"
			"Computed by vtile %1.<br><br>"
			"See: <br>"
			"<b>\"Vertex-based Delaunay Triangulation of Meshes of Arbitrary Topological "
			"Type\"</b> (the vertex-based tiling), which fixes the face-based tiling of<br>"
			"<i>M. Eck, T. DeRose, T. Duchamp, H. Hoppe, M. Lounsbery, W. Stuetzle</i><br>"
			"<b>\"Multiresolution Analysis of Arbitrary Meshes\"</b><br>"
			"SIGGRAPH '95, Computer Graphics Annual Conference Series, pages 173-182.")
			.arg(vt_version());
	case FP_VORONOI_REMESHING:
		return QString(
			"Remeshes a triangle mesh of any topological type with <b>subdivision "
			"connectivity</b>: the Delaunay base mesh of the Vertex-based Voronoi Tiling "
			"(with the same Target tiles, Random seed and Cut ratio), subdivided 1-to-4 "
			"<i>Level</i> times, so F<sub>base</sub>&middot;4<sup>Level</sup> triangles, "
			"every vertex placed on the input surface.<br>"
			"vtile first parametrizes the mesh over the base mesh, fold-free (mean-value "
			"coordinates inside each tile, pieced together across the tiles): every input "
			"vertex gets a base triangle and barycentric coordinates in it. The remesh "
			"has the input's Euler characteristic, boundary loops and components, also "
			"for meshes with boundaries, several parts, any genus, or non-orientable; the "
			"same seed gives the same remesh on every run.<br>"
			"Output: a layer <i>&lt;mesh&gt;_subdivision_remesh</i> (face quality = base "
			"triangle); the log has its distance to the input, its L2 stretch and its "
			"angles. The input layer stays the current one and is not changed.<br>"
			"The mesh must be manifold, without duplicate or degenerate faces; use "
			"Filters &gt; Cleaning and Repairing first if it is not. A level whose remesh "
			"would not fit in memory is refused.<br>"
			"Computed by vtile %1.<br><br>"
			"See: <br>"
			"<i>M. Eck, T. DeRose, T. Duchamp, H. Hoppe, M. Lounsbery, W. Stuetzle</i><br>"
			"<b>\"Multiresolution Analysis of Arbitrary Meshes\"</b><br>"
			"SIGGRAPH '95, Computer Graphics Annual Conference Series, pages 173-182 "
			"(the parametrization over the base mesh and the remesh), and<br>"
			"<b>\"Vertex-based Delaunay Triangulation of Meshes of Arbitrary Topological "
			"Type\"</b> (the vertex-based tiling that gives the base mesh).")
			.arg(vt_version());
	default:
		assert(0);
		return "Unknown Filter";
	}
}

FilterVtilePlugin::FilterClass FilterVtilePlugin::getClass(Action *a) VTILE_MESHLAB_GETCLASS_CONST
{
	switch (ID(a)) {
	case FP_VORONOI_TILING:
		return FilterClass(Remeshing | VertexColoring | FaceColoring);
	case FP_VORONOI_REMESHING:
		return Remeshing;
	default:
		assert(0);
		return Generic;
	}
}

vtile_meshlab::compat::Arity FilterVtilePlugin::filterArity(Action *) const
{
	return SINGLE_MESH;
}

int FilterVtilePlugin::getRequirements(Action *)
{
	return MeshModel::MM_NONE;
}

int FilterVtilePlugin::getPreConditions(Action *) const
{
	return MeshModel::MM_FACENUMBER;
}

int FilterVtilePlugin::postCondition(Action *a) const
{
	// The remeshing filter only adds a layer (see below for why the vertex
	// and face numbers).
	if (ID(a) == FP_VORONOI_REMESHING)
		return MeshModel::MM_VERTNUMBER | MeshModel::MM_FACENUMBER;
	// The input's colour and quality change: per vertex with the
	// vertex-based method, per face with the face-based one (whose tiles are
	// sets of faces). The filter also adds layers: declaring vertex and face
	// numbers changed turns MeshLab's live preview off, which would add the
	// layers again at every change of a parameter.
	return MeshModel::MM_VERTCOLOR | MeshModel::MM_VERTQUALITY | MeshModel::MM_FACECOLOR |
	       MeshModel::MM_FACEQUALITY | MeshModel::MM_VERTNUMBER | MeshModel::MM_FACENUMBER;
}

#if VTILE_MESHLAB_API == 202202
RichParameterList FilterVtilePlugin::initParameterList(const QAction *action, const MeshModel &)
{
	RichParameterList par;
	addParameters(ID(action), par);
	return par;
}
#else
void FilterVtilePlugin::initParameterSet(QAction *action, MeshModel &, RichParameterList &par)
{
	addParameters(ID(action), par);
}
#endif

/// The parameters both filters take to tile: TargetTiles, Seed, CutRatio
/// (names, types and defaults shared; `tiles` and `result` word the help).
static void addTilingParameters(RichParameterList &par, const QString &tiles,
                                const QString &result)
{
	const vt_options d = vt_options_default();
	par.addParam(RichInt("TargetTiles", int(d.target_tiles), "Target tiles",
		"Add farthest-point seeds until there are at least this many " + tiles +
		".<br>0 gives as few tiles as the conditions allow."));
	par.addParam(RichInt("Seed", int(d.seed), "Random seed",
		"Seed of the random choices (0 or more). The same seed gives the same " + result +
		" on every run, and the same as the vtile command line with --seed."));
	par.addParam(RichFloat("CutRatio", float(d.cut_ratio), "Cut ratio",
		"Condition (5) of Eck et al.: two adjacent cuts of a tile must together be longer "
		"than this fraction of the tile's perimeter, else seeds are added. In [0, 1); "
		"0 disables the condition."));
}

void FilterVtilePlugin::addParameters(FilterId id, RichParameterList &par) const
{
	const vt_options d = vt_options_default();
	switch (id) {
	case FP_VORONOI_TILING:
		addTilingParameters(par, "tiles", "tiling");
		par.addParam(RichEnum("Method", int(d.method), kMethods, "Method",
			"vertex-based: the paper's tiling, grown from seed vertices (always succeeds).<br>"
			"face-based (Eck et al.): the original tiling grown from seed faces, the paper's "
			"baseline; it can fail (condition (3) at a vertex whose faces are all seeds). "
			"Its tiles are sets of faces: the input's faces get the tile's colour and "
			"quality."));
		par.addParam(RichBool("ColorInput", true, "Colour the input by tile",
			"Write each vertex's tile into its vertex quality (-1 for a vertex in no "
			"triangle) and the tile's colour into its vertex colour (adjacent tiles get "
			"different colours)."));
		par.addParam(RichBool("AddRetriangulated", true, "Add the retriangulated mesh",
			"Add a layer with the mesh split along the tile borders (new vertices at edge "
			"midpoints and face centroids), so that every face lies in one tile: face "
			"quality = tile, face colour = the tile's colour."));
		par.addParam(RichBool("AddBaseMesh", false, "Add the Delaunay base mesh",
			"Add a layer with the Delaunay base mesh: one vertex per tile, at its seed "
			"(vertex quality = tile), one triangle per point where three tiles meet."));
		break;
	case FP_VORONOI_REMESHING:
		// TargetTiles, Seed and CutRatio exactly as the tiling filter's.
		addTilingParameters(par, "tiles (the base mesh's vertices)", "remesh");
		par.addParam(RichInt("Level", int(vt_remesh_options_default().level), "Level",
			"Subdivision level j (1 or more): the base mesh's triangles are split 1-to-4 j "
			"times, so the remesh has F<sub>base</sub>&middot;4<sup>j</sup> triangles. A "
			"level whose remesh would not fit in memory is refused. Same as the vtile "
			"command line's --remesh-level."));
		break;
	default:
		assert(0);
	}
}

#if VTILE_MESHLAB_API == 202202
std::map<std::string, QVariant> FilterVtilePlugin::applyFilter(const QAction *action,
                                                               const RichParameterList &par,
                                                               MeshDocument &md, unsigned int &,
                                                               vcg::CallBackPos *cb)
{
	QString error;
	if (!run(ID(action), md, par, cb, error))
		throw MLException(error); // how MeshLab 2022.02 learns that a filter failed
	return {};
}
#else
bool FilterVtilePlugin::applyFilter(QAction *action, MeshDocument &md,
                                    const RichParameterList &par, vcg::CallBackPos *cb)
{
	errorMessage.clear();
	return run(ID(action), md, par, cb, errorMessage);
}
#endif

bool FilterVtilePlugin::run(FilterId id, MeshDocument &md, const RichParameterList &par,
                            vcg::CallBackPos *cb, QString &error)
{
	error.clear();
	bool ok = false;
	try {
		if (id == FP_VORONOI_TILING)
			ok = applyVoronoiTiling(md, par, cb, error);
		else if (id == FP_VORONOI_REMESHING)
			ok = applyVoronoiRemeshing(md, par, cb, error);
		if (!ok && error.isEmpty())
			error = "Unknown filter.";
	} catch (const std::exception &e) {
		// A parameter missing from a script, for instance (MLException).
		ok = false;
		error = QString("Unexpected error: %1").arg(e.what());
	} catch (...) {
		ok = false;
		error = "Unexpected error.";
	}
	if (!ok) {
		// meshlabserver prints the log but not the error message: log it too.
		vtile_meshlab::compat::logLine(*this, GLLogStream::WARNING,
		                               filterName(id) + " failed: " + error);
	}
	return ok;
}

MeshModel *FilterVtilePlugin::currentMeshAndParameters(MeshDocument &md,
                                                       const RichParameterList &par,
                                                       const char *verb,
                                                       vtile_meshlab::Options &opts,
                                                       QString &error)
{
	MeshModel *input = md.mm();
	if (input == nullptr) {
		error = QString("There is no mesh to %1: open one first.").arg(verb);
		return nullptr;
	}
	if (!readTilingParameters(par, opts.core, error))
		return nullptr;
	return input;
}

bool FilterVtilePlugin::tileAndLog(MeshDocument &md, MeshModel &input,
                                   const vtile_meshlab::Options &opts, vcg::CallBackPos *cb,
                                   QString &error)
{
	const vtile_meshlab::Result r = vtile_meshlab::tile(md, input, opts, cb);
	if (!r.ok) {
		error = r.error;
		return false;
	}
	for (const QString &line : r.log)
		vtile_meshlab::compat::logLine(*this, GLLogStream::FILTER, line);
	return true;
}

bool FilterVtilePlugin::applyVoronoiTiling(MeshDocument &md, const RichParameterList &par,
                                           vcg::CallBackPos *cb, QString &error)
{
	vtile_meshlab::Options opts;
	MeshModel *input = currentMeshAndParameters(md, par, "tile", opts, error);
	if (input == nullptr)
		return false;
	const int method = par.getEnum("Method");
	if (method < 0 || method >= kMethods.size()) {
		error = QString("Invalid parameter: Method is %1; it must be 0 (vertex-based) "
		                "or 1 (face-based).").arg(method);
		return false;
	}
	opts.core.method = method == 0 ? VT_METHOD_VERTEX : VT_METHOD_FACE;
	opts.colorInput = par.getBool("ColorInput");
	opts.addRetriangulated = par.getBool("AddRetriangulated");
	opts.addBaseMesh = par.getBool("AddBaseMesh");
	return tileAndLog(md, *input, opts, cb, error);
}

bool FilterVtilePlugin::readTilingParameters(const RichParameterList &par, vt_options &opts,
                                             QString &error)
{
	const int targetTiles = par.getInt("TargetTiles");
	const int seed = par.getInt("Seed");
	if (targetTiles < 0) {
		error = QString("Invalid parameter: Target tiles (TargetTiles) is %1; it must "
		                "be 0 or more.").arg(targetTiles);
		return false;
	}
	if (seed < 0) {
		error = QString("Invalid parameter: Random seed (Seed) is %1; it must be 0 or "
		                "more.").arg(seed);
		return false;
	}
	opts.target_tiles = uint32_t(targetTiles);
	opts.seed = uint64_t(seed);
	opts.cut_ratio = vtile_meshlab::floatParameterToDouble(par.getFloat("CutRatio"));
	return true;
}

bool FilterVtilePlugin::applyVoronoiRemeshing(MeshDocument &md, const RichParameterList &par,
                                              vcg::CallBackPos *cb, QString &error)
{
	vtile_meshlab::Options opts;
	MeshModel *input = currentMeshAndParameters(md, par, "remesh", opts, error);
	if (input == nullptr)
		return false;
	const int level = par.getInt("Level");
	if (level < 1) {
		error = QString("Invalid parameter: Level is %1; it must be 1 or more (Vertex-based "
		                "Voronoi Tiling with Add the Delaunay base mesh gives level 0, the "
		                "base mesh itself).").arg(level);
		return false;
	}
	opts.core.method = VT_METHOD_VERTEX;
	opts.colorInput = false;
	opts.addRetriangulated = false;
	opts.addBaseMesh = false;
	opts.remeshLevel = unsigned(level);
	opts.filterName = filterName(FP_VORONOI_REMESHING);
	return tileAndLog(md, *input, opts, cb, error);
}

MESHLAB_PLUGIN_NAME_EXPORTER(FilterVtilePlugin)
