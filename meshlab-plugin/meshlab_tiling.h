// Runs vtile (through its C API, include/vtile.h) on a MeshLab mesh and writes
// the results back into the document. Conversion only: no algorithm here.
//
// SPDX-License-Identifier: MIT

#ifndef VTILE_MESHLAB_MESHLAB_TILING_H
#define VTILE_MESHLAB_MESHLAB_TILING_H

#include "meshlab_compat.h"

#include <QString>
#include <QStringList>

#include <vtile.h>

namespace vtile_meshlab {

/// What to tile and what to write.
struct Options
{
	/// The core's options (target tiles, seed, cut ratio, method).
	/// Default: vt_options_default().
	vt_options core = vt_options_default();
	/// Write each input vertex's tile into its quality and its tile's colour
	/// into its colour (quality -1 and grey for a vertex in no triangle).
	/// Default: true.
	bool colorInput = true;
	/// Add a layer with the mesh retriangulated along the tile borders: face
	/// quality = tile, face colour = the tile's colour. Default: true.
	bool addRetriangulated = true;
	/// Add a layer with the Delaunay base mesh: one vertex per tile, at its
	/// seed, vertex quality = tile, vertex colour = the tile's colour.
	/// Default: false.
	bool addBaseMesh = false;
	/// Also parametrize the mesh over the base mesh and add a layer
	/// `<mesh>_subdivision_remesh` with the remesh: the base mesh subdivided
	/// 1-to-4 this many times, every vertex on the surface (vt_remesh_new; the
	/// vertex-based method only). 0: no remesh. Default: 0.
	unsigned remeshLevel = 0;
	/// The name of the filter, for the log and the messages.
	/// Default: "Vertex-based Voronoi Tiling".
	QString filterName = "Vertex-based Voronoi Tiling";
};

/// The outcome of tile().
struct Result
{
	/// True when the mesh was tiled and the outputs written.
	bool ok = false;
	/// When !ok: what went wrong, for the user (names the problem and, for a
	/// bad mesh, points to MeshLab's Cleaning and Repairing filters).
	QString error;
	/// Lines for MeshLab's log: statistics on success.
	QStringList log;
};

/// Tiles `input` (a layer of `md`; deleted vertices and faces are skipped)
/// and writes the outputs `opts` asks for. Reports progress through `cb`
/// (may be NULL). Never throws; on failure the document is left as it was.
/// The current layer is not changed.
Result tile(MeshDocument &md, MeshModel &input, const Options &opts, vcg::CallBackPos *cb);

/// The double closest to what the user typed for a float parameter: MeshLab
/// stores RichFloat values as float, and 0.1f is not 0.1. Returns the
/// shortest decimal that reads back as `f`, as a double (0.1f gives 0.1).
double floatParameterToDouble(float f);

} // namespace vtile_meshlab

#endif
