//! The export as one glTF 2.0 binary: the surface's mesh (positions,
//! normals, tangents with their handedness in w, the texture coordinates
//! the bake covers), one PBR material made from the bake by the fitted
//! [`Conversion`], the scene's camera, and its lights (`KHR_lights_punctual`;
//! lights that move with the camera are the camera node's children).

use glam::{DMat4, DQuat, DVec3, Vec3};
use serde_json::{Value, json};

use super::bake::BakedMaterial;
use super::fit::{Conversion, light_scale};
use super::{ExportError, maps, pbr};
use crate::geometry::Mesh;
use crate::scene::{LightKind, LightSpace, Scene, SceneMatrices};

/// The GLB of `scene`'s surface with `baked` converted by `conversion`.
pub fn write_glb(scene: &Scene, baked: &BakedMaterial, conversion: &Conversion) -> Result<Vec<u8>, ExportError> {
    crate::geometry::check_mesh_budget(&scene.shape)?;
    let mesh = crate::geometry::build(&scene.shape);
    let mut doc = Document::default();
    let primitive = doc.mesh(&mesh);
    let material = doc.material(scene, baked, conversion)?;
    let matrices = SceneMatrices::new(scene, 4.0 / 3.0);
    let view_to_world = scene.camera.view_matrix().inverse();
    let model = view_to_world * matrices.model_view;
    let mut nodes = vec![json!({"name": "surface", "mesh": 0, "matrix": columns(model)})];
    let (camera_lights, world_lights) = doc.lights(scene, &matrices);
    let camera_children: Vec<usize> = (0..camera_lights.len()).map(|k| 2 + k).collect();
    let mut camera = json!({"name": "camera", "camera": 0, "matrix": columns(view_to_world)});
    if !camera_children.is_empty() {
        camera["children"] = json!(camera_children);
    }
    nodes.push(camera);
    nodes.extend(camera_lights);
    let first_world = nodes.len();
    let world_count = world_lights.len();
    nodes.extend(world_lights);
    let roots: Vec<usize> = [0, 1].into_iter().chain(first_world..first_world + world_count).collect();
    let mut root = json!({
        "asset": {"version": "2.0", "generator": "phongmix"},
        "scene": 0,
        "scenes": [{"nodes": roots}],
        "nodes": nodes,
        "meshes": [{"name": "surface", "primitives": [{"attributes": primitive, "indices": 4, "material": material, "mode": 4}]}],
        "materials": [doc.material_json.take()],
        "cameras": [{"type": "perspective", "perspective": {
            "yfov": f64::from(scene.camera.fov_y_deg).to_radians(),
            "znear": scene.camera.near(),
        }}],
        "extensionsUsed": ["KHR_materials_specular", "KHR_materials_ior", "KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": doc.light_defs}},
        "samplers": [doc.sampler],
        "images": doc.images,
        "textures": doc.textures,
        "bufferViews": doc.views,
        "accessors": doc.accessors,
        "buffers": [{"byteLength": doc.bin.len()}],
    });
    if doc.light_count == 0 {
        root["extensionsUsed"] = json!(["KHR_materials_specular", "KHR_materials_ior"]);
        if let Some(o) = root.as_object_mut() {
            o.remove("extensions");
        }
    }
    let text = serde_json::to_vec(&root).map_err(|e| ExportError::Encode(e.to_string()))?;
    Ok(crate::model::export::glb_container(&text, &doc.bin))
}

/// A column-major 4 × 4 matrix as glTF writes it.
fn columns(m: DMat4) -> Vec<f64> {
    m.to_cols_array().to_vec()
}

/// The JSON arrays and the binary chunk, growing as parts are added.
#[derive(Default)]
struct Document {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
    images: Vec<Value>,
    textures: Vec<Value>,
    sampler: Value,
    material_json: Option<Value>,
    light_defs: Vec<Value>,
    light_count: usize,
}

impl Document {
    /// Appends `bytes` as a buffer view (4-byte aligned), its index.
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        let mut view = json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len()});
        if let Some(target) = target {
            view["target"] = json!(target);
        }
        self.views.push(view);
        self.views.len() - 1
    }

    fn accessor(&mut self, bytes: &[u8], count: usize, kind: &str, component: u32, target: u32) -> usize {
        let view = self.view(bytes, Some(target));
        self.accessors.push(json!({"bufferView": view, "componentType": component, "count": count, "type": kind}));
        self.accessors.len() - 1
    }

    /// The mesh's five accessors (indices last, at 4): the attributes object.
    fn mesh(&mut self, mesh: &Mesh) -> Value {
        let n = mesh.positions.len();
        let (lo, hi) = bounds(&mesh.positions);
        let position = self.accessor(bytemuck::cast_slice(&mesh.positions), n, "VEC3", 5126, 34962);
        self.accessors[position]["min"] = json!(lo.to_array());
        self.accessors[position]["max"] = json!(hi.to_array());
        let normal = self.accessor(bytemuck::cast_slice(&mesh.normals), n, "VEC3", 5126, 34962);
        let tangents: Vec<[f32; 4]> = mesh
            .tangents
            .iter()
            .zip(&mesh.handedness)
            .map(|(t, &w)| [t.x, t.y, t.z, if w < 0.0 { -1.0 } else { 1.0 }])
            .collect();
        let tangent = self.accessor(bytemuck::cast_slice(&tangents), n, "VEC4", 5126, 34962);
        let uv = self.accessor(bytemuck::cast_slice(&mesh.uvs), n, "VEC2", 5126, 34962);
        let indices = counter_clockwise(mesh);
        self.accessor(bytemuck::cast_slice(&indices), indices.len(), "SCALAR", 5125, 34963);
        json!({"POSITION": position, "NORMAL": normal, "TANGENT": tangent, "TEXCOORD_0": uv})
    }

    /// An embedded 8-bit RGB PNG texture, its texture index.
    fn texture(&mut self, name: &str, width: u32, height: u32, values: &[f32]) -> Result<usize, ExportError> {
        let png = maps::png_bytes(name, (width, height), maps::Encoding::Srgb8, &[], values)?;
        let view = self.view(&png, None);
        self.images.push(json!({"name": name, "bufferView": view, "mimeType": "image/png"}));
        self.textures.push(json!({"sampler": 0, "source": self.images.len() - 1}));
        Ok(self.textures.len() - 1)
    }

    /// The material from the bake: its index (0).
    fn material(&mut self, scene: &Scene, baked: &BakedMaterial, c: &Conversion) -> Result<usize, ExportError> {
        let (w, h) = (baked.width, baked.height);
        let (wrap_s, wrap_t) = scene.shape.periodic();
        let wrap = |repeat: bool| if repeat { 10497 } else { 33071 };
        self.sampler = json!({"magFilter": 9729, "minFilter": 9987, "wrapS": wrap(wrap_s), "wrapT": wrap(wrap_t)});
        let ambient_light = scene.ambient_light.as_dvec3();
        let texels: Vec<_> = (0..baked.beta.len()).map(|i| baked.material_at(i)).collect();
        let plane = |pick: &dyn Fn(&crate::shading::BlendedMaterial) -> DVec3| -> Vec<f32> {
            texels.iter().flat_map(|m| pick(m).as_vec3().to_array()).collect()
        };
        let base = self.texture("baseColor", w, h, &plane(&|m| m.diffuse))?;
        let rough =
            self.texture("metallicRoughness", w, h, &plane(&|m| DVec3::new(1.0, c.roughness(m.shininess), 0.0)))?;
        let specular = self.texture("specularColor", w, h, &plane(&|m| m.specular))?;
        let emissive = self.texture("emissive", w, h, &plane(&|m| m.ambient * ambient_light))?;
        let mut material = json!({
            "name": "phongmix",
            "doubleSided": true,
            "pbrMetallicRoughness": {
                "baseColorTexture": {"index": base},
                "metallicFactor": 0.0,
                "roughnessFactor": 1.0,
                "metallicRoughnessTexture": {"index": rough},
            },
            "emissiveTexture": {"index": emissive},
            "emissiveFactor": [1.0, 1.0, 1.0],
            "extensions": {
                "KHR_materials_specular": {"specularColorTexture": {"index": specular}},
                "KHR_materials_ior": {"ior": c.ior()},
            },
        });
        if let Some(normals) = &baked.normal {
            let encoded: Vec<f32> = normals.iter().flat_map(|n| n.map(|v| v * 0.5 + 0.5)).collect();
            let normal = self.texture("normal", w, h, &encoded)?;
            material["normalTexture"] = json!({"index": normal});
        }
        self.material_json = Some(material);
        Ok(0)
    }

    /// The scene's shining lights as nodes: (camera's children, world roots).
    fn lights(&mut self, scene: &Scene, matrices: &SceneMatrices) -> (Vec<Value>, Vec<Value>) {
        let target = matrices.model_view.transform_point3(scene.camera.target.as_dvec3());
        let view_to_world = scene.camera.view_matrix().inverse();
        let (mut in_camera, mut in_world) = (Vec::new(), Vec::new());
        for (light, at) in crate::scene::shining(&scene.lights).zip(matrices.lights()) {
            let colour = pbr::decode(light.radiance().as_dvec3());
            let peak = colour.max_element();
            let reference = if at.w > 0.0 { at.truncate().distance(target) } else { 1.0 };
            let index = self.light_defs.len();
            let kind = match light.kind {
                LightKind::Point => "point",
                LightKind::Directional => "directional",
            };
            let tint = if peak > 0.0 { colour / peak } else { DVec3::ONE };
            self.light_defs.push(json!({
                "type": kind,
                "color": tint.to_array(),
                "intensity": peak * light_scale(light.kind, reference),
            }));
            // The light's frame: the camera's (view space) or the world's.
            let local = match light.space {
                LightSpace::View => *at,
                LightSpace::World => view_to_world * *at,
            };
            let node = match light.kind {
                LightKind::Point => json!({"name": "light", "translation": local.truncate().to_array(),
                    "extensions": {"KHR_lights_punctual": {"light": index}}}),
                LightKind::Directional => {
                    let toward = local.truncate().normalize_or(DVec3::Z);
                    let rotation = DQuat::from_rotation_arc(DVec3::Z, toward);
                    json!({"name": "light", "rotation": rotation.to_array(),
                        "extensions": {"KHR_lights_punctual": {"light": index}}})
                }
            };
            match light.space {
                LightSpace::View => in_camera.push(node),
                LightSpace::World => in_world.push(node),
            }
        }
        self.light_count = self.light_defs.len();
        (in_camera, in_world)
    }
}

/// The mesh's triangles wound counter-clockwise about their vertex normals,
/// as glTF's front faces are: phongmix draws without culling and ignores
/// the winding, but a double-sided glTF material reverses the normal of a
/// face seen from its back, so a clockwise triangle would be shaded from
/// the wrong side.
fn counter_clockwise(mesh: &Mesh) -> Vec<u32> {
    let mut indices = mesh.indices.clone();
    for t in indices.chunks_exact_mut(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| i as usize);
        let face = (mesh.positions[b] - mesh.positions[a]).cross(mesh.positions[c] - mesh.positions[a]);
        let normal = mesh.normals[a] + mesh.normals[b] + mesh.normals[c];
        if face.dot(normal) < 0.0 {
            t.swap(1, 2);
        }
    }
    indices
}

fn bounds(points: &[Vec3]) -> (Vec3, Vec3) {
    points.iter().fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
}
