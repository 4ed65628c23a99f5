//! The pieces of a split mesh: its triangles grouped by shared nodes. After the crack faces
//! are split ([`super::split`]), two triangles on either side of a crack share no node, so
//! the groups are the pieces the cracks cut the body into; the run decides separation from
//! the geometry ([`crate::geometry::pieces`]), and the tests hold the two to agree.

use super::split::root;
use super::Mesh;

/// The piece of every triangle \[-\], numbered 0, 1, ... in the order of their first
/// triangle. Reads the triangles of `mesh`.
pub fn triangle_pieces(mesh: &Mesh) -> Vec<usize> {
    let n = mesh.n_nodes();
    let mut parent: Vec<usize> = (0..n).collect();
    for t in &mesh.triangles {
        let a = root(&mut parent, t[0] as usize);
        for &v in &t[1..] {
            let b = root(&mut parent, v as usize);
            if a != b {
                parent[b] = a;
            }
        }
    }
    let mut label = vec![usize::MAX; n];
    let mut next = 0;
    mesh.triangles
        .iter()
        .map(|t| {
            let r = root(&mut parent, t[0] as usize);
            if label[r] == usize::MAX {
                label[r] = next;
                next += 1;
            }
            label[r]
        })
        .collect()
}

/// The number of pieces of `mesh` (0 without triangles).
pub fn count(mesh: &Mesh) -> usize {
    triangle_pieces(mesh).into_iter().max().map_or(0, |m| m + 1)
}
