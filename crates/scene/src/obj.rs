//! Wavefront OBJ meshes through `tobj`: triangulated, one index per vertex (positions, normals
//! and texcoords re-indexed together), all models of the file merged into one mesh.

use std::path::Path;

use crate::mesh::{DrawStyle, Mesh, Primitive, smooth_normals};

/// Loads `path`. Normals are generated smooth when the file has none; texcoords and vertex
/// colours are kept when every model has them.
pub fn load_obj(path: &Path) -> Result<Mesh, String> {
    let opts = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ..Default::default()
    };
    let (models, _materials) = tobj::load_obj(path, &opts)
        .map_err(|e| format!("cannot load OBJ `{}`: {e}", path.display()))?;
    if models.is_empty() {
        return Err(format!("OBJ `{}` has no geometry", path.display()));
    }
    let all = |f: fn(&tobj::Mesh) -> bool| models.iter().all(|m| f(&m.mesh));
    let (has_n, has_t, has_c) = (
        all(|m| !m.normals.is_empty()),
        all(|m| !m.texcoords.is_empty()),
        all(|m| !m.vertex_color.is_empty()),
    );
    let mut out = Mesh {
        positions: Vec::new(),
        normals: Vec::new(),
        texcoords: Vec::new(),
        colors: Vec::new(),
        indices: Vec::new(),
        primitive: Primitive::Triangles,
        draw: DrawStyle::Elements,
    };
    for model in &models {
        let m = &model.mesh;
        let base = out.positions.len() as u32;
        let n = m.positions.len() / 3;
        out.positions
            .extend(m.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
        if has_n {
            out.normals.extend(
                m.normals
                    .chunks_exact(3)
                    .map(|p| [p[0], p[1], p[2]])
                    .take(n),
            );
        }
        if has_t {
            out.texcoords
                .extend(m.texcoords.chunks_exact(2).map(|p| [p[0], p[1]]).take(n));
        }
        if has_c {
            out.colors.extend(
                m.vertex_color
                    .chunks_exact(3)
                    .map(|p| [p[0], p[1], p[2], 1.0])
                    .take(n),
            );
        }
        for &i in &m.indices {
            if i as usize >= n {
                return Err(format!(
                    "OBJ `{}`: model `{}` has an index {i} past its {n} vertices",
                    path.display(),
                    model.name
                ));
            }
            out.indices.push(base + i);
        }
    }
    let len = out.positions.len();
    if (has_n && out.normals.len() != len)
        || (has_t && out.texcoords.len() != len)
        || (has_c && out.colors.len() != len)
    {
        return Err(format!(
            "OBJ `{}`: attribute arrays of different lengths",
            path.display()
        ));
    }
    if !has_n {
        out.normals = smooth_normals(&out.positions, &out.indices);
    }
    Ok(out)
}
