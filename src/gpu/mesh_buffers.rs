//! A mesh's vertex streams and indices on the GPU.

use eframe::wgpu;

use super::GpuError;
use crate::geometry::Mesh;
use crate::scene::{Camera, Shape};

/// A mesh on the GPU with what it was made from.
pub(super) struct GpuMesh {
    pub shape: Shape,
    /// The camera and aspect (bits) a view-clipped mesh was clipped for; None: the whole mesh.
    pub view: Option<(Camera, u64)>,
    pub streams: [wgpu::Buffer; 5],
    pub indices: wgpu::Buffer,
    pub index_count: u32,
    pub vertex_count: usize,
}

/// Refuses meshes whose largest buffer exceeds the device's limit, before
/// anything is built or allocated.
pub(super) fn check_mesh_size(device: &wgpu::Device, vertices: usize, indices: usize) -> Result<(), GpuError> {
    let limit = device.limits().max_buffer_size;
    let bytes = (vertices as u64 * 12).max(indices as u64 * 4);
    if bytes > limit || u32::try_from(vertices).is_err() {
        return Err(GpuError::MeshTooLarge { vertices, bytes, limit });
    }
    Ok(())
}

/// Puts `mesh` (of `shape`) on the GPU in `slot`. The buffers are reused
/// while the mesh fits them (dragging a resolution slider writes into them
/// instead of creating 18 MB of buffers per step), and grow with a quarter
/// of headroom when it does not; the index list is skipped when only the
/// shape's parameters, not its grid, changed (`whole`: the mesh is the
/// shape's whole grid, not a view-clipped part of it).
pub(super) fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    slot: &mut Option<GpuMesh>,
    shape: Shape,
    mesh: &Mesh,
    whole: bool,
) -> Result<(), GpuError> {
    check_mesh_size(device, mesh.vertex_count(), mesh.indices.len())?;
    let streams: [&[u8]; 5] = [
        bytemuck::cast_slice(&mesh.positions),
        bytemuck::cast_slice(&mesh.normals),
        bytemuck::cast_slice(&mesh.tangents),
        bytemuck::cast_slice(&mesh.uvs),
        bytemuck::cast_slice(&mesh.handedness),
    ];
    let indices: &[u8] = bytemuck::cast_slice(&mesh.indices);
    let fits = |m: &GpuMesh| {
        let fit = |buffer: &wgpu::Buffer, bytes: &[u8]| reusable(buffer.size(), bytes.len() as u64);
        m.streams.iter().zip(streams).all(|(b, d)| fit(b, d)) && fit(&m.indices, indices)
    };
    let same_indices = |m: &GpuMesh| {
        whole
            && m.view.is_none()
            && m.index_count as usize == mesh.indices.len()
            && m.shape.kind() == shape.kind()
            && m.shape.resolution() == shape.resolution()
            // Models share the kind and the (0, 0) grid, not their triangles.
            && (shape.is_parametric() || m.shape == shape)
    };
    match slot {
        Some(gpu) if fits(gpu) => {
            for (buffer, data) in gpu.streams.iter().zip(streams) {
                write(queue, buffer, data);
            }
            if !same_indices(gpu) {
                write(queue, &gpu.indices, indices);
            }
            gpu.shape = shape;
            gpu.view = None;
            gpu.index_count = mesh.indices.len() as u32;
            gpu.vertex_count = mesh.vertex_count();
        }
        _ => {
            let buffer = |label: &str, contents: &[u8], usage: wgpu::BufferUsages| {
                let size = (contents.len() as u64 + contents.len() as u64 / 4).max(4).next_multiple_of(4);
                let usage = usage | wgpu::BufferUsages::COPY_DST;
                let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size,
                    usage,
                    mapped_at_creation: false,
                });
                write(queue, &buffer, contents);
                buffer
            };
            let vertex = wgpu::BufferUsages::VERTEX;
            let [p, n, t, uv, h] = streams;
            *slot = Some(GpuMesh {
                shape,
                view: None,
                streams: [
                    buffer("positions", p, vertex),
                    buffer("normals", n, vertex),
                    buffer("tangents", t, vertex),
                    buffer("uvs", uv, vertex),
                    buffer("handedness", h, vertex),
                ],
                indices: buffer("indices", indices, wgpu::BufferUsages::INDEX),
                index_count: mesh.indices.len() as u32,
                vertex_count: mesh.vertex_count(),
            });
        }
    }
    Ok(())
}

/// A buffer of `capacity` bytes takes `needed` bytes: it is large enough
/// and not more than four times too large (memory a shrunk mesh would hold).
fn reusable(capacity: u64, needed: u64) -> bool {
    capacity >= needed && capacity <= needed.max(1 << 16).saturating_mul(4)
}

/// Writes `bytes` at the start of `buffer` (nothing for an empty slice,
/// which wgpu would refuse to stage); a multiple of 4 bytes.
pub(super) fn write(queue: &wgpu::Queue, buffer: &wgpu::Buffer, bytes: &[u8]) {
    if !bytes.is_empty() {
        queue.write_buffer(buffer, 0, bytes);
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn buffers_are_reused_while_the_mesh_fits_and_is_not_far_smaller() {
        assert!(super::reusable(1000, 1000));
        assert!(super::reusable(1250, 1000));
        assert!(!super::reusable(999, 1000));
        assert!(!super::reusable(40 << 20, 1 << 20), "a mesh a tenth the size gets its own buffers");
        assert!(super::reusable(1 << 16, 10), "small buffers are kept for tiny meshes");
    }
}
