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

int FilterVtilePlugin::postCondition(Action *) const
{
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

void FilterVtilePlugin::addParameters(FilterId id, RichParameterList &par) const
{
	const vt_options d = vt_options_default();
	switch (id) {
	case FP_VORONOI_TILING:
		par.addParam(RichInt("TargetTiles", int(d.target_tiles), "Target tiles",
			"Add farthest-point seeds until there are at least this many tiles.<br>"
			"0 gives as few tiles as the conditions allow."));
		par.addParam(RichInt("Seed", int(d.seed), "Random seed",
			"Seed of the random choices (0 or more). The same seed gives the same tiling on "
			"every run, and the same as the vtile command line with --seed."));
		par.addParam(RichFloat("CutRatio", float(d.cut_ratio), "Cut ratio",
			"Condition (5) of Eck et al.: two adjacent cuts of a tile must together be longer "
			"than this fraction of the tile's perimeter, else seeds are added. In [0, 1); "
			"0 disables the condition."));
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
		ok = id == FP_VORONOI_TILING && applyVoronoiTiling(md, par, cb, error);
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
		                               "Vertex-based Voronoi Tiling failed: " + error);
	}
	return ok;
}

bool FilterVtilePlugin::applyVoronoiTiling(MeshDocument &md, const RichParameterList &par,
                                           vcg::CallBackPos *cb, QString &error)
{
	MeshModel *input = md.mm();
	if (input == nullptr) {
		error = "There is no mesh to tile: open one first.";
		return false;
	}

	vtile_meshlab::Options opts;
	const int targetTiles = par.getInt("TargetTiles");
	const int seed = par.getInt("Seed");
	const int method = par.getEnum("Method");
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
	if (method < 0 || method >= kMethods.size()) {
		error = QString("Invalid parameter: Method is %1; it must be 0 (vertex-based) "
		                "or 1 (face-based).").arg(method);
		return false;
	}
	opts.core.target_tiles = uint32_t(targetTiles);
	opts.core.seed = uint64_t(seed);
	opts.core.cut_ratio = vtile_meshlab::floatParameterToDouble(par.getFloat("CutRatio"));
	opts.core.method = method == 0 ? VT_METHOD_VERTEX : VT_METHOD_FACE;
	opts.colorInput = par.getBool("ColorInput");
	opts.addRetriangulated = par.getBool("AddRetriangulated");
	opts.addBaseMesh = par.getBool("AddBaseMesh");

	const vtile_meshlab::Result r = vtile_meshlab::tile(md, *input, opts, cb);
	if (!r.ok) {
		error = r.error;
		return false;
	}
	for (const QString &line : r.log)
		vtile_meshlab::compat::logLine(*this, GLLogStream::FILTER, line);
	return true;
}

MESHLAB_PLUGIN_NAME_EXPORTER(FilterVtilePlugin)
