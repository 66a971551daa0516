//! Shortest paths from another engine that is exact on a workspace (a grid map's, see
//! `map_paths`): the roadmap asks it first where an environment has one. No twin: the reference
//! has no grid engine, and a workspace with one is judged against the GPPC rules (tests).

use crate::geometry::P2;

/// An engine's shortest paths on the same free space as the environment's, or a subset of what
/// it allows (a grid map's engine allows touching a double corner, which its rectangles' plugs
/// close; it never passes where they do not).
pub trait ExactPaths: Send + Sync {
    /// The corners strictly between `a` and `b` of a shortest path from `a` to `b` (workspace
    /// units): Some(None) when `b` cannot be reached, None where this engine does not answer
    /// (a point it does not take, or `halted` said stop): the roadmap answers then.
    fn corners(&self, a: P2, b: P2, halted: &dyn Fn() -> bool) -> Option<Option<Vec<P2>>>;
}
