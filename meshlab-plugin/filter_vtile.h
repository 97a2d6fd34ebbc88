// vtile's MeshLab filter plugin: "Vertex-based Voronoi Tiling" in
// Filters > Remeshing (and Color Creation), for MeshLab 2020.09.
//
// The plugin only declares the filter and its parameters; the conversion
// between MeshLab's mesh and vtile's C API is in meshlab_tiling.h.
//
// SPDX-License-Identifier: MIT

#ifndef VTILE_MESHLAB_FILTER_VTILE_H
#define VTILE_MESHLAB_FILTER_VTILE_H

#include <common/interfaces.h>

class FilterVtilePlugin : public QObject, public MeshFilterInterface
{
	Q_OBJECT
	MESHLAB_PLUGIN_IID_EXPORTER(MESH_FILTER_INTERFACE_IID)
	Q_INTERFACES(MeshFilterInterface)

public:
	enum { FP_VORONOI_TILING };

	FilterVtilePlugin();

	QString pluginName() const override;
	QString filterName(FilterIDType filter) const override;
	QString filterInfo(FilterIDType filter) const override;
	FilterClass getClass(QAction *a) override;
	FILTER_ARITY filterArity(QAction *a) const override;
	int getRequirements(QAction *a) override;
	int getPreConditions(QAction *a) const override;
	int postCondition(QAction *a) const override;
	void initParameterSet(QAction *a, MeshModel &m, RichParameterList &par) override;
	bool applyFilter(QAction *a, MeshDocument &md, const RichParameterList &par,
	                 vcg::CallBackPos *cb) override;

private:
	/// Reads the parameters and runs vtile_meshlab::tile; false with
	/// errorMessage set on failure.
	bool applyVoronoiTiling(MeshDocument &md, const RichParameterList &par,
	                        vcg::CallBackPos *cb);
};

#endif
