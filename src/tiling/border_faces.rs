//! The border face list: the faces with corners in more than one tile, each
//! pushed when it becomes one and swap-removed when it stops, batch by batch
//! of growth. Its order orders the closed cuts (each is walked again from its
//! first face in the list, and a closed cut's seed goes half-way along it), so
//! it is kept exactly as those batches make it.
//!
//! Growth never reads the list. During the first complete growth, whose
//! batches are large (up to a third of the mesh), it is kept on a thread of
//! its own ([`Keeper`]) from the tile changes growth hands over, in order,
//! against its own copy of the labels: the same batches give the same list,
//! and growth goes on meanwhile. When growth first completes, the list comes
//! back to the tiler's thread, which keeps the batch that completed it (in
//! parts on threads: the borders are needed next) and the later ones (a new
//! cell each) without a hand-over per restart.

use super::marks::Bits;
use crate::connectivity::Connectivity;
use crate::ids::{FaceId, TileId, VertexId};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::thread::{Scope, ScopedJoinHandle};
use vtile_prefetch::prefetch;

/// The faces with corners in more than one tile, in list order.
pub struct BorderFaces {
    pub faces: Vec<FaceId>,
    /// Each face's slot in `faces` (`u32::MAX` if not there).
    pub slot: Vec<u32>,
    /// A bit per face: whether it is in `faces` (what most updates ask; 1/32
    /// of `slot`'s size, so it mostly stays in cache).
    pub is_border: Bits,
    /// Scratch of [`Self::update`]: faces and their new status.
    changes: Vec<(FaceId, bool)>,
    /// Changes since the open trial began: a face pushed (`None`), or removed
    /// from a slot.
    log: Option<Vec<(FaceId, Option<u32>)>>,
    /// Faces that stayed in the list but changed slot (a swap-remove's last
    /// face, an undone one's displaced face), since [`Self::take_moved`]:
    /// the slots that order the closed cuts.
    moved: Vec<FaceId>,
}

impl BorderFaces {
    /// No border face, for `face_count` faces.
    pub fn new(face_count: usize) -> Self {
        BorderFaces {
            faces: Vec::new(),
            slot: vec![u32::MAX; face_count],
            is_border: Bits::new(face_count),
            changes: Vec::new(),
            log: None,
            moved: Vec::new(),
        }
    }

    /// The faces that changed slot since the last call, in any order, with
    /// repeats (see `moved`); clears them.
    pub fn take_moved(&mut self, into: &mut Vec<FaceId>) {
        into.clear();
        std::mem::swap(into, &mut self.moved);
    }

    /// Brings the list in step with `labels` after the tiles of `relabelled`
    /// changed (or they settled), in that order; `split`: the reads in parts
    /// on threads where the batch is large.
    pub fn update(
        &mut self,
        conn: &Connectivity,
        labels: &[TileId],
        relabelled: &[VertexId],
        split: bool,
    ) {
        // First the faces whose status differs from their bit, at each
        // relabelled corner in order: reads only, each vertex on its own, so
        // that the misses overlap (vertices come in growth order, all over
        // the mesh when many tiles grow at once), in parts on threads for
        // large batches, put together in order.
        let mut changes = std::mem::take(&mut self.changes);
        changes.clear();
        let is_border = &self.is_border;
        // (A vertex is a ring of about six faces' work.)
        let parts = if split {
            crate::parallel::parts(6 * relabelled.len())
        } else {
            1
        };
        if parts == 1 {
            border_changes(conn, labels, is_border, relabelled, &mut changes);
        } else {
            let chunk = relabelled.len().div_ceil(parts).max(1);
            let lists = crate::parallel::map(parts, |i| {
                let mut part = Vec::new();
                let vs = relabelled.chunks(chunk).nth(i).unwrap_or(&[]);
                border_changes(conn, labels, is_border, vs, &mut part);
                part
            });
            lists.iter().for_each(|l| changes.extend_from_slice(l));
        }
        // Then the list, in that order, as if face by face: a face seen at
        // two corners changes at the first (its status is the same at both).
        for &(f, is) in &changes {
            if is == self.is_border.get(f.idx()) {
                continue;
            }
            self.is_border.set(f.idx(), is);
            let slot = self.slot[f.idx()];
            if is {
                self.slot[f.idx()] = self.faces.len() as u32;
                self.faces.push(f);
                if let Some(log) = &mut self.log {
                    log.push((f, None));
                }
            } else {
                let last = *self.faces.last().expect("non-empty");
                self.faces.swap_remove(slot as usize);
                if last != f {
                    self.slot[last.idx()] = slot;
                    self.moved.push(last);
                }
                self.slot[f.idx()] = u32::MAX;
                if let Some(log) = &mut self.log {
                    log.push((f, Some(slot)));
                }
            }
        }
        self.changes = changes;
    }

    /// Opens a trial: the changes from now on are logged.
    pub fn checkpoint(&mut self) {
        self.log = Some(Vec::new());
    }

    /// Closes the open trial, keeping its changes.
    pub fn commit(&mut self) {
        self.log = None;
    }

    /// Goes back to the open trial's start, in the same order.
    pub fn undo(&mut self) {
        let log = self
            .log
            .take()
            .expect("a trial is undone after its checkpoint");
        for (f, op) in log.into_iter().rev() {
            match op {
                None => {
                    self.faces.pop();
                    self.slot[f.idx()] = u32::MAX;
                    self.is_border.set(f.idx(), false);
                }
                Some(slot) => {
                    self.is_border.set(f.idx(), true);
                    let slot = slot as usize;
                    if slot == self.faces.len() {
                        self.faces.push(f);
                    } else {
                        let moved = self.faces[slot];
                        self.slot[moved.idx()] = self.faces.len() as u32;
                        self.faces.push(moved);
                        self.faces[slot] = f;
                        self.moved.push(moved);
                    }
                    self.slot[f.idx()] = slot as u32;
                }
            }
        }
    }
}

/// Appends to `changes` the faces at each of `vertices`, in ring order,
/// whose border status under `labels` differs from their bit in
/// `is_border`, with the new status.
fn border_changes(
    conn: &Connectivity,
    labels: &[TileId],
    is_border: &Bits,
    vertices: &[VertexId],
    changes: &mut Vec<(FaceId, bool)>,
) {
    let offs = conn.ring_offsets();
    let flat = conn.ring_vertices_flat();
    for (i, &v) in vertices.iter().enumerate() {
        // The vertices come all over the mesh: their rings are asked for
        // ahead, in two steps (where a ring starts, then its tiles).
        if let Some(&w) = vertices.get(i + 16) {
            prefetch(offs, w.idx());
        }
        if let Some(&w) = vertices.get(i + 8) {
            let o = offs[w.idx()] as usize;
            prefetch(flat, o);
            prefetch(conn.ring_faces_flat(), o);
            prefetch(labels, w.idx());
        }
        if let Some(&w) = vertices.get(i + 4) {
            for &x in conn.ring(w) {
                prefetch(labels, x.idx());
            }
        }
        // Face k of the ring has corners v, ring[k] and ring[k + 1]: its
        // tiles read along the ring, not through each triangle.
        let ring = conn.ring(v);
        let lv = labels[v.idx()];
        if ring.is_empty() {
            continue;
        }
        let mut next = labels[ring[0].idx()];
        for (k, &f) in conn.ring_faces(v).iter().enumerate() {
            let here = next;
            next = labels[ring.get(k + 1).unwrap_or(&ring[0]).idx()];
            if !f.is_valid() {
                continue;
            }
            debug_assert_eq!(
                here != lv || next != lv,
                super::borders::is_border_face(conn, labels, f)
            );
            let is = here != lv || next != lv;
            if is != is_border.get(f.idx()) {
                changes.push((f, is));
            }
        }
    }
}

/// A batch handed to the list's thread: each vertex whose tile changed with
/// its tile now, the first `relabelled` of them growth's relabelled vertices
/// (whose faces the batch updates), the rest seeds labelled before they
/// settle (whose tile only is copied).
struct Batch {
    tiles: Vec<(VertexId, TileId)>,
    relabelled: usize,
}

/// The list on a thread of its own.
struct Beside<'s> {
    batches: Sender<Batch>,
    /// Batches' buffers handed back, for the next ones.
    spare: Receiver<Vec<(VertexId, TileId)>>,
    thread: ScopedJoinHandle<'s, BorderFaces>,
}

/// Keeps the border face list, here or (until first asked for) on a thread of
/// its own: the same list either way.
pub struct Keeper<'s> {
    /// The list, while it is kept here.
    here: BorderFaces,
    beside: Option<Beside<'s>>,
    /// Unit tests: while the list is on its thread, the same list kept here
    /// too, compared with the thread's when it comes back.
    #[cfg(test)]
    shadow: Option<BorderFaces>,
}

impl<'s> Keeper<'s> {
    /// A keeper with no border face; on a thread of its own in `scope` if
    /// `beside` and a thread can be started.
    pub fn new<'e: 's>(conn: &'e Connectivity, scope: &'s Scope<'s, 'e>, beside: bool) -> Self {
        let here = |here| Keeper {
            here,
            beside: None,
            #[cfg(test)]
            shadow: None,
        };
        if !beside {
            return here(BorderFaces::new(conn.face_count()));
        }
        let (batches, inbox) = channel();
        let (give_back, spare) = channel();
        let started = std::thread::Builder::new()
            .name("vtile-borders".into())
            .spawn_scoped(scope, move || keep_beside(conn, inbox, give_back));
        match started {
            Ok(thread) => Keeper {
                here: BorderFaces::new(0),
                beside: Some(Beside {
                    batches,
                    spare,
                    thread,
                }),
                #[cfg(test)]
                shadow: Some(BorderFaces::new(conn.face_count())),
            },
            Err(_) => here(BorderFaces::new(conn.face_count())),
        }
    }

    /// After a batch of growth: `labels` the tiles now, `relabelled` the
    /// vertices whose tile changed or that settled, in order, `early` the
    /// seeds whose tile was set before they settle.
    pub fn batch(
        &mut self,
        conn: &Connectivity,
        labels: &[TileId],
        relabelled: &[VertexId],
        early: &[VertexId],
    ) {
        let Some(b) = &mut self.beside else {
            self.here.update(conn, labels, relabelled, true);
            return;
        };
        #[cfg(test)]
        if let Some(shadow) = &mut self.shadow {
            shadow.update(conn, labels, relabelled, false);
        }
        let mut tiles = b.spare.try_recv().unwrap_or_default();
        tiles.clear();
        tiles.extend(
            relabelled
                .iter()
                .chain(early)
                .map(|&v| (v, labels[v.idx()])),
        );
        let batch = Batch {
            tiles,
            relabelled: relabelled.len(),
        };
        // If the thread is gone, it panicked: joining it in `get` passes the
        // panic on (if `get` is never reached, the scope's end panics in
        // its stead). A panic is a bug either way; the C API catches it.
        let _ = b.batches.send(batch);
    }

    /// The list, up to date with every batch; from now on kept here.
    pub fn get(&mut self) -> &mut BorderFaces {
        if let Some(b) = self.beside.take() {
            drop(b.batches);
            self.here = b
                .thread
                .join()
                .unwrap_or_else(|p| std::panic::resume_unwind(p));
            #[cfg(test)]
            if let Some(shadow) = self.shadow.take() {
                let same = shadow.faces == self.here.faces && shadow.slot == self.here.slot;
                assert!(same, "the border face list kept on its thread differs");
            }
        }
        &mut self.here
    }
}

/// The list's thread: every batch in turn against its own copy of the tiles,
/// until the tiler hangs up; then the list goes back.
fn keep_beside(
    conn: &Connectivity,
    inbox: Receiver<Batch>,
    give_back: Sender<Vec<(VertexId, TileId)>>,
) -> BorderFaces {
    let mut list = BorderFaces::new(conn.face_count());
    let mut labels = vec![TileId::INVALID; conn.vertex_count()];
    let mut relabelled = Vec::new();
    for batch in inbox {
        for &(v, t) in &batch.tiles {
            labels[v.idx()] = t;
        }
        relabelled.clear();
        relabelled.extend(batch.tiles[..batch.relabelled].iter().map(|&(v, _)| v));
        list.update(conn, &labels, &relabelled, false);
        let _ = give_back.send(batch.tiles);
    }
    list
}
