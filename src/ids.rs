//! Typed indices: an index of one kind can never be passed as another.

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[repr(transparent)]
        #[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
        pub struct $name(pub u32);

        // Not every id type needs every item (LoopId has no "none" yet).
        #[allow(dead_code)]
        impl $name {
            /// The invalid value (`u32::MAX`): "no such element".
            pub const INVALID: $name = $name(u32::MAX);

            /// The index as `usize`, for indexing arrays.
            #[inline]
            pub fn idx(self) -> usize {
                self.0 as usize
            }

            /// Whether this is not [`Self::INVALID`].
            #[inline]
            pub fn is_valid(self) -> bool {
                self.0 != u32::MAX
            }
        }

        impl From<usize> for $name {
            #[inline]
            fn from(i: usize) -> Self {
                debug_assert!(i < u32::MAX as usize);
                $name(i as u32)
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "{}", self.0)
            }
        }
    };
}

id_type!(
    /// A vertex of a mesh.
    VertexId
);
id_type!(
    /// A triangle of a mesh.
    FaceId
);
id_type!(
    /// An undirected edge of a mesh (see [`crate::connectivity::Connectivity`]).
    EdgeId
);
id_type!(
    /// A tile of a tiling; also the vertex of the base mesh that stands for it.
    TileId
);
id_type!(
    /// A connected component of a mesh.
    ComponentId
);
id_type!(
    /// A cut of a tiling: a maximal curve along which two tiles meet.
    CutId
);
id_type!(
    /// A boundary loop of a mesh.
    LoopId
);
