// vtile's MeshLab filter plugin: "Vertex-based Voronoi Tiling" in
// Filters > Remeshing (and Color Creation) and "Vertex-based Voronoi
// Remeshing" in Filters > Remeshing, for MeshLab 2020.09 and 2022.02.
//
// The plugin only declares the filter and its parameters; the conversion
// between MeshLab's mesh and vtile's C API is in meshlab_tiling.h, the
// differences between the two MeshLab versions in meshlab_compat.h.
//
// SPDX-License-Identifier: MIT

#ifndef VTILE_MESHLAB_FILTER_VTILE_H
#define VTILE_MESHLAB_FILTER_VTILE_H

#include "meshlab_compat.h"
#include "meshlab_tiling.h"

#include <vtile.h>

class FilterVtilePlugin : public QObject, public vtile_meshlab::compat::FilterBase
{
	Q_OBJECT
#if VTILE_MESHLAB_API == 202202
	MESHLAB_PLUGIN_IID_EXPORTER(FILTER_PLUGIN_IID)
	Q_INTERFACES(FilterPlugin)
#else
	MESHLAB_PLUGIN_IID_EXPORTER(MESH_FILTER_INTERFACE_IID)
	Q_INTERFACES(MeshFilterInterface)
#endif

public:
	using Action = vtile_meshlab::compat::Action;
	using FilterId = vtile_meshlab::compat::FilterId;

	enum { FP_VORONOI_TILING, FP_VORONOI_REMESHING };

	FilterVtilePlugin();

	QString pluginName() const override;
	QString filterName(FilterId filter) const override;
	QString filterInfo(FilterId filter) const override;
	FilterClass getClass(Action *a) VTILE_MESHLAB_GETCLASS_CONST override;
	vtile_meshlab::compat::Arity filterArity(Action *a) const override;
	int getRequirements(Action *a) override;
	int getPreConditions(Action *a) const override;
	int postCondition(Action *a) const override;
#if VTILE_MESHLAB_API == 202202
	// The overloads by action and by document stay visible.
	using FilterPlugin::filterInfo;
	using FilterPlugin::filterName;
	using FilterPlugin::initParameterList;
	RichParameterList initParameterList(const QAction *a, const MeshModel &m) override;
	/// Throws MLException with the message when the filter fails.
	std::map<std::string, QVariant> applyFilter(const QAction *a, const RichParameterList &par,
	                                            MeshDocument &md, unsigned int &postConditionMask,
	                                            vcg::CallBackPos *cb) override;
#else
	void initParameterSet(QAction *a, MeshModel &m, RichParameterList &par) override;
	/// Returns false with errorMessage set when the filter fails.
	bool applyFilter(QAction *a, MeshDocument &md, const RichParameterList &par,
	                 vcg::CallBackPos *cb) override;
#endif

private:
	/// The parameters of filter `id` (both versions).
	void addParameters(FilterId id, RichParameterList &par) const;
	/// Runs filter `id`; false with `error` set on failure, after logging it
	/// (both versions).
	bool run(FilterId id, MeshDocument &md, const RichParameterList &par, vcg::CallBackPos *cb,
	         QString &error);
	/// Reads the parameters and runs vtile_meshlab::tile; false with `error`
	/// set on failure.
	bool applyVoronoiTiling(MeshDocument &md, const RichParameterList &par,
	                        vcg::CallBackPos *cb, QString &error);
	/// Reads the parameters and runs vtile_meshlab::tile with a remesh level;
	/// false with `error` set on failure.
	bool applyVoronoiRemeshing(MeshDocument &md, const RichParameterList &par,
	                           vcg::CallBackPos *cb, QString &error);
	/// The current layer, with TargetTiles, Seed and CutRatio read into
	/// `opts.core` (both filters); NULL with `error` set when there is no
	/// mesh to `verb` ("tile", "remesh") or a parameter is out of range.
	static MeshModel *currentMeshAndParameters(MeshDocument &md, const RichParameterList &par,
	                                           const char *verb, vtile_meshlab::Options &opts,
	                                           QString &error);
	/// Runs vtile_meshlab::tile and writes its log lines into MeshLab's log;
	/// false with `error` set on failure (both filters).
	bool tileAndLog(MeshDocument &md, MeshModel &input, const vtile_meshlab::Options &opts,
	                vcg::CallBackPos *cb, QString &error);
	/// TargetTiles, Seed and CutRatio (both filters) into `opts`; false with
	/// `error` set when one is out of range.
	static bool readTilingParameters(const RichParameterList &par, vt_options &opts,
	                                 QString &error);
};

#endif
