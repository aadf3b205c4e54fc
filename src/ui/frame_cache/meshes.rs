//! egui's tessellated meshes as [`UiDraw`]s: held back while their
//! texture is not on the GPU, split by how they can be shaded (large fills
//! skip the texture fetch, opaque ones the blend) and into chunks with
//! their own bounds (a partial redraw skips the chunks outside its area).

use std::ops::Range;

use eframe::egui::{self, epaint};
use eframe::egui_wgpu;

use super::plan::{FrameTextures, Plan, current_texture};
use crate::gpu::{UiDraw, UiShading};

/// Appends the meshes of `primitives` to the plan's frame, holding back
/// those whose texture is not on the GPU yet; false for a primitive egui
/// must draw (a callback inside a shape).
pub(super) fn add_meshes(
    plan: &mut Plan,
    primitives: Vec<epaint::ClippedPrimitive>,
    ctx: &egui::Context,
    renderer: &egui_wgpu::Renderer,
    textures: &mut FrameTextures,
) -> bool {
    for epaint::ClippedPrimitive { clip_rect, primitive } in primitives {
        let epaint::Primitive::Mesh(mesh) = primitive else { return false };
        if mesh.indices.is_empty() {
            continue;
        }
        let own = (mesh.texture_id == egui::TextureId::default()).then(|| textures.own_font.clone()).flatten();
        let Some(texture) = own.or_else(|| current_texture(ctx, renderer, mesh.texture_id)) else {
            textures.missing = true;
            continue;
        };
        let frame = &mut plan.frame;
        let base_vertex = (frame.vertices.len() / crate::gpu::UI_VERTEX_SIZE) as i32;
        let first = frame.indices.len() as u32;
        frame.vertices.extend_from_slice(bytemuck::cast_slice(&mesh.vertices));
        frame.indices.extend_from_slice(&mesh.indices);
        for (run, shading) in shading_runs(&mesh) {
            for indices in chunks(run) {
                frame.draws.push(UiDraw {
                    clip: [clip_rect.min.x, clip_rect.min.y, clip_rect.max.x, clip_rect.max.y],
                    bounds: index_bounds(&mesh, indices.clone()),
                    texture: texture.clone(),
                    indices: first + indices.start as u32..first + indices.end as u32,
                    base_vertex,
                    shading,
                });
                plan.draw_textures.push(mesh.texture_id);
            }
        }
    }
    true
}

/// Indices per draw at most: a partial redraw skips the chunks outside its
/// area (and lavapipe splits longer indexed draws at 1023 indices anyway).
const CHUNK_INDICES: usize = 1020;

/// `run` cut into consecutive chunks of at most [`CHUNK_INDICES`].
fn chunks(run: Range<usize>) -> impl Iterator<Item = Range<usize>> {
    let end = run.end;
    run.step_by(CHUNK_INDICES).map(move |start| start..(start + CHUNK_INDICES).min(end))
}

/// The bounding box (points: min x, min y, max x, max y) of the vertices
/// `mesh.indices[indices]` name.
fn index_bounds(mesh: &epaint::Mesh, indices: Range<usize>) -> [f32; 4] {
    let mut bounds = egui::Rect::NOTHING;
    for &index in mesh.indices.get(indices).unwrap_or_default() {
        if let Some(vertex) = mesh.vertices.get(index as usize) {
            bounds.extend_with(vertex.pos);
        }
    }
    [bounds.min.x, bounds.min.y, bounds.max.x, bounds.max.y]
}

/// Fills smaller than this (square points) stay in the textured draw
/// around them: a draw call costs more than it saves below about a tile.
const MIN_FILL_AREA: f32 = 64.0 * 64.0;

/// How one triangle can be shaded: with the texture, or (only egui's
/// white texel sampled) as a fill, opaque when every corner is.
fn triangle_shading(corners: &[&epaint::Vertex; 3]) -> UiShading {
    if corners.iter().any(|v| v.uv != epaint::WHITE_UV) {
        UiShading::Textured
    } else if corners.iter().all(|v| v.color.a() == 255) {
        UiShading::OpaqueFill
    } else {
        UiShading::Fill
    }
}

/// The mesh's indices as consecutive runs (in painting order) with the
/// pipeline each is drawn with: large runs of fill triangles skip the
/// texture fetch (and, when opaque, the blend); small ones stay textured.
fn shading_runs(mesh: &epaint::Mesh) -> Vec<(Range<usize>, UiShading)> {
    let mut raw: Vec<(Range<usize>, UiShading, f32)> = Vec::new();
    for (t, triangle) in mesh.indices.chunks_exact(3).enumerate() {
        let corner = |k: usize| mesh.vertices.get(triangle[k] as usize);
        let (shading, corners) = match (corner(0), corner(1), corner(2)) {
            (Some(a), Some(b), Some(c)) => (triangle_shading(&[a, b, c]), Some([a, b, c])),
            _ => (UiShading::Textured, None),
        };
        let area = match (shading, corners) {
            (UiShading::Fill | UiShading::OpaqueFill, Some([a, b, c])) => triangle_area(a.pos, b.pos, c.pos),
            _ => 0.0,
        };
        match raw.last_mut() {
            Some((range, run, run_area)) if *run == shading => {
                range.end = 3 * t + 3;
                *run_area += area;
            }
            _ => raw.push((3 * t..3 * t + 3, shading, area)),
        }
    }
    let mut runs: Vec<(Range<usize>, UiShading)> = Vec::new();
    for (range, shading, area) in raw {
        let shading = if area >= MIN_FILL_AREA { shading } else { UiShading::Textured };
        match runs.last_mut() {
            Some((last, run)) if *run == shading => last.end = range.end,
            _ => runs.push((range, shading)),
        }
    }
    runs
}

fn triangle_area(a: egui::Pos2, b: egui::Pos2, c: egui::Pos2) -> f32 {
    0.5 * ((b - a).x * (c - a).y - (b - a).y * (c - a).x).abs()
}

#[cfg(test)]
mod tests {
    use eframe::egui::{self, epaint};

    #[test]
    fn long_runs_become_chunks_with_their_own_bounds() {
        let chunks: Vec<_> = super::chunks(6..2046).collect();
        assert_eq!(chunks, vec![6..1026, 1026..2046]);
        assert_eq!(super::chunks(0..3).collect::<Vec<_>>(), vec![0..3]);
        let mut mesh = epaint::Mesh::default();
        let corner = |x: f32, y: f32| egui::pos2(x, y);
        mesh.add_colored_rect(egui::Rect::from_min_max(corner(1.0, 2.0), corner(3.0, 4.0)), egui::Color32::RED);
        mesh.add_colored_rect(egui::Rect::from_min_max(corner(10.0, 20.0), corner(30.0, 40.0)), egui::Color32::RED);
        assert_eq!(super::index_bounds(&mesh, 0..6), [1.0, 2.0, 3.0, 4.0]);
        assert_eq!(super::index_bounds(&mesh, 6..12), [10.0, 20.0, 30.0, 40.0]);
    }

    #[test]
    fn large_fills_skip_the_texture_and_opaque_ones_the_blend() {
        use crate::gpu::UiShading;
        let rect = |size: f32| egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(size, size));
        let runs = |build: &dyn Fn(&mut epaint::Mesh)| {
            let mut mesh = epaint::Mesh::default();
            build(&mut mesh);
            super::shading_runs(&mesh).into_iter().map(|(_, s)| s).collect::<Vec<_>>()
        };
        assert_eq!(runs(&|m| m.add_colored_rect(rect(200.0), egui::Color32::RED)), vec![UiShading::OpaqueFill]);
        let translucent = egui::Color32::from_rgba_premultiplied(100, 0, 0, 100);
        assert_eq!(runs(&|m| m.add_colored_rect(rect(200.0), translucent)), vec![UiShading::Fill]);
        assert_eq!(runs(&|m| m.add_colored_rect(rect(10.0), egui::Color32::RED)), vec![UiShading::Textured]);
        // A glyph-like textured quad between two panels keeps the order.
        let order = runs(&|m| {
            m.add_colored_rect(rect(200.0), egui::Color32::RED);
            let uv = egui::Rect::from_min_max(egui::pos2(0.1, 0.1), egui::pos2(0.2, 0.2));
            m.add_rect_with_uv(rect(8.0), uv, egui::Color32::WHITE);
            m.add_colored_rect(rect(300.0), egui::Color32::BLUE);
        });
        assert_eq!(order, vec![UiShading::OpaqueFill, UiShading::Textured, UiShading::OpaqueFill]);
    }
}
