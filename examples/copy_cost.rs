//! What a full-window copy costs on the current adapter, as whole-process
//! CPU per copy (all threads: on lavapipe its rasterizer threads too) and
//! wall time: the frame cache's copy (`shaders/frame_cache.wgsl`: the
//! texture coordinate in a vec4 varying, which llvmpipe's linear
//! rasterizer takes) against the same copy with a vec2 varying (its
//! general path). `cargo run --release --example copy_cost [WxH]`;
//! `LP_PERF=no_rast_linear` turns llvmpipe's linear path off.

use std::time::Instant;

use eframe::wgpu;

const SHADER: &str = r#"
@group(0) @binding(0) var kept: texture_2d<f32>;
@group(0) @binding(1) var kept_sampler: sampler;
struct Wide { @builtin(position) clip: vec4f, @location(0) uv: vec4f }
struct Narrow { @builtin(position) clip: vec4f, @location(0) uv: vec2f }
fn corner(i: u32) -> vec2f {
    var corners = array<vec2f, 6>(vec2f(0.0, 0.0), vec2f(1.0, 0.0), vec2f(0.0, 1.0), vec2f(0.0, 1.0), vec2f(1.0, 0.0), vec2f(1.0, 1.0));
    return corners[i];
}
@vertex fn vs_wide(@builtin(vertex_index) i: u32) -> Wide {
    let uv = corner(i);
    return Wide(vec4f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0), vec4f(uv, 0.0, 1.0));
}
@vertex fn vs_narrow(@builtin(vertex_index) i: u32) -> Narrow {
    let uv = corner(i);
    return Narrow(vec4f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0), uv);
}
@fragment fn fs_wide(v: Wide) -> @location(0) vec4f { return textureSample(kept, kept_sampler, v.uv.xy); }
@fragment fn fs_narrow(v: Narrow) -> @location(0) vec4f { return textureSample(kept, kept_sampler, v.uv); }
"#;

/// Seconds of CPU this process has used (user + system, all threads).
fn process_cpu() -> f64 {
    phongmix::accuracy::process_cpu().unwrap_or_default().as_secs_f64()
}

fn main() {
    let size = std::env::args().nth(1).unwrap_or_else(|| "1280x800".into());
    let (w, h) =
        size.split_once('x').and_then(|(w, h)| Some((w.parse().ok()?, h.parse().ok()?))).unwrap_or((1280u32, 800u32));
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
    let Ok(adapter) = pollster::block_on(instance.request_adapter(&Default::default())) else {
        eprintln!("copy_cost: no adapter");
        return;
    };
    let Ok((device, queue)) = pollster::block_on(adapter.request_device(&Default::default())) else {
        eprintln!("copy_cost: no device");
        return;
    };
    let format = wgpu::TextureFormat::Bgra8Unorm;
    let texture = |usage| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: None,
            size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    };
    let kept = texture(wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST);
    let pixels: Vec<u8> = (0..w * h * 4).map(|i| (i * 7 % 251) as u8).collect();
    let layout = wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(w * 4), rows_per_image: None };
    queue.write_texture(kept.as_image_copy(), &pixels, layout, kept.size());
    let screen = texture(wgpu::TextureUsages::RENDER_ATTACHMENT);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: None,
        source: wgpu::ShaderSource::Wgsl(SHADER.into()),
    });
    let sampler = device.create_sampler(&Default::default());
    println!("{} at {w}×{h}", adapter.get_info().name);
    for (name, vs, fs) in
        [("vec4 varying (the frame cache's)", "vs_wide", "fs_wide"), ("vec2 varying", "vs_narrow", "fs_narrow")]
    {
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: None,
            layout: None,
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some(vs),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(fs),
                compilation_options: Default::default(),
                targets: &[Some(format.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        let kept_view = kept.create_view(&Default::default());
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&kept_view) },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&sampler) },
            ],
        });
        let view = screen.create_view(&Default::default());
        let copy = || {
            let mut encoder = device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: None,
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &view,
                        resolve_target: None,
                        depth_slice: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    depth_stencil_attachment: None,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &bind_group, &[]);
                pass.draw(0..6, 0..1);
            }
            queue.submit([encoder.finish()]);
            let _ = device.poll(wgpu::PollType::wait_indefinitely());
        };
        (0..5).for_each(|_| copy());
        let rounds = 200;
        let (cpu, wall) = (process_cpu(), Instant::now());
        (0..rounds).for_each(|_| copy());
        let per = |seconds: f64| 1000.0 * seconds / f64::from(rounds);
        println!(
            "{name:34} {:.2} ms CPU, {:.2} ms wall per copy",
            per(process_cpu() - cpu),
            per(wall.elapsed().as_secs_f64())
        );
    }
}
