//! A mesh's vertex streams and indices on the GPU.

use eframe::wgpu;
use eframe::wgpu::util::DeviceExt;

use super::GpuError;
use crate::geometry::Mesh;
use crate::scene::{Camera, Shape};

/// A mesh on the GPU with what it was made from.
pub(super) struct GpuMesh {
    pub shape: Shape,
    /// The camera and aspect (bits) a view-clipped mesh was clipped for; None: the whole mesh.
    pub view: Option<(Camera, u64)>,
    pub streams: [wgpu::Buffer; 4],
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

/// Puts `mesh` (of `shape`) on the GPU in `slot`. Buffers of the same size
/// are rewritten in place; the index list is skipped when only the shape's
/// parameters, not its grid, changed.
pub(super) fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    slot: &mut Option<GpuMesh>,
    shape: Shape,
    mesh: &Mesh,
) -> Result<(), GpuError> {
    check_mesh_size(device, mesh.vertex_count(), mesh.indices.len())?;
    let streams: [&[u8]; 4] = [
        bytemuck::cast_slice(&mesh.positions),
        bytemuck::cast_slice(&mesh.normals),
        bytemuck::cast_slice(&mesh.tangents),
        bytemuck::cast_slice(&mesh.uvs),
    ];
    let same_grid = |m: &GpuMesh| m.shape.kind() == shape.kind() && m.shape.resolution() == shape.resolution();
    match slot {
        Some(gpu) if gpu.vertex_count == mesh.vertex_count() && gpu.index_count as usize == mesh.indices.len() => {
            for (buffer, data) in gpu.streams.iter().zip(streams) {
                queue.write_buffer(buffer, 0, data);
            }
            if !same_grid(gpu) {
                queue.write_buffer(&gpu.indices, 0, bytemuck::cast_slice(&mesh.indices));
            }
            gpu.shape = shape;
            gpu.view = None;
        }
        _ => {
            let buffer = |label: &str, contents: &[u8], usage| {
                let usage = usage | wgpu::BufferUsages::COPY_DST;
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents, usage })
            };
            let vertex = wgpu::BufferUsages::VERTEX;
            let [p, n, t, uv] = streams;
            *slot = Some(GpuMesh {
                shape,
                view: None,
                streams: [
                    buffer("positions", p, vertex),
                    buffer("normals", n, vertex),
                    buffer("tangents", t, vertex),
                    buffer("uvs", uv, vertex),
                ],
                indices: buffer("indices", bytemuck::cast_slice(&mesh.indices), wgpu::BufferUsages::INDEX),
                index_count: mesh.indices.len() as u32,
                vertex_count: mesh.vertex_count(),
            });
        }
    }
    Ok(())
}
