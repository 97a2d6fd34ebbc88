// The differences between the plugin interfaces of MeshLab 2020.09 (Debian
// 12) and MeshLab 2022.02 (Debian 13), in one place. The filter is written
// once (filter_vtile.*, meshlab_tiling.*); this header gives it the base
// class, the argument types and the few calls that were renamed.
//
// VTILE_MESHLAB_API is set by CMakeLists.txt from the MeshLab headers found:
// 202009 (src/common/interfaces.h) or 202202
// (src/common/plugins/interfaces/filter_plugin.h).
//
// SPDX-License-Identifier: MIT

#ifndef VTILE_MESHLAB_MESHLAB_COMPAT_H
#define VTILE_MESHLAB_MESHLAB_COMPAT_H

#ifndef VTILE_MESHLAB_API
#error "VTILE_MESHLAB_API must be 202009 or 202202 (set by meshlab-plugin/CMakeLists.txt)"
#endif

#if VTILE_MESHLAB_API == 202202
#include <common/mlexception.h>
#include <common/plugins/interfaces/filter_plugin.h>
#elif VTILE_MESHLAB_API == 202009
#include <common/interfaces.h>
#else
#error "VTILE_MESHLAB_API must be 202009 or 202202"
#endif

#include <QString>

namespace vtile_meshlab {
namespace compat {

#if VTILE_MESHLAB_API == 202202

/// The filter plugins' base class: MeshFilterInterface before 2022.02.
using FilterBase = FilterPlugin;
/// The filter methods take `const QAction *` from 2022.02 on.
using Action = const QAction;
/// A filter's id within its plugin.
using FilterId = MeshLabPlugin::ActionIDType;
/// filterArity's return type (FILTER_ARITY before 2022.02).
using Arity = FilterPlugin::FilterArity;

/// Removes a layer (by id from 2022.02 on, by pointer before).
inline void removeLayer(MeshDocument &md, MeshModel *layer)
{
	md.delMesh(static_cast<unsigned int>(layer->id()));
}

/// The bounding box and normals after the coordinates changed.
inline void updateBoxAndNormals(MeshModel &m)
{
	m.updateBoxAndNormals();
}

/// One line into the plugin's log, taken literally (not a printf format).
inline void logLine(const FilterBase &plugin, GLLogStream::Levels level, const QString &line)
{
	plugin.log(level, line.toStdString());
}

/// MeshLab's filters that repair what vtile refuses, by their names in this
/// version (the error messages point to them).
constexpr const char *kRepairNonManifoldEdges =
	"\"Repair non Manifold Edges\" (method Remove Faces or Split Vertices)";
/// After "Remove Unreferenced Vertices" 2022.02 compacts by itself.
constexpr const char *kCompactHint = "";
/// A face that refers to a deleted vertex: what makes the mesh consistent.
constexpr const char *kInconsistentHint =
	"Try exporting the mesh and importing it again.";

#else // 202009

using FilterBase = MeshFilterInterface;
using Action = QAction;
using FilterId = MeshFilterInterface::FilterIDType;
using Arity = MeshFilterInterface::FILTER_ARITY;

inline void removeLayer(MeshDocument &md, MeshModel *layer)
{
	md.delMesh(layer);
}

inline void updateBoxAndNormals(MeshModel &m)
{
	m.UpdateBoxAndNormals();
}

inline void logLine(FilterBase &plugin, GLLogStream::Levels level, const QString &line)
{
	plugin.Log(level, "%s", qUtf8Printable(line));
}

constexpr const char *kRepairNonManifoldEdges =
	"\"Repair non Manifold Edges by removing faces\" or \"Repair non Manifold Edges by "
	"splitting vertices\"";
constexpr const char *kCompactHint = " and \"Compact faces\"";
constexpr const char *kInconsistentHint =
	"Try \"Compact faces\" and \"Compact vertices\" in Filters > Cleaning and Repairing.";

#endif

} // namespace compat
} // namespace vtile_meshlab

/// getClass() is a const member from 2022.02 on.
#if VTILE_MESHLAB_API == 202202
#define VTILE_MESHLAB_GETCLASS_CONST const
#else
#define VTILE_MESHLAB_GETCLASS_CONST
#endif

#endif
