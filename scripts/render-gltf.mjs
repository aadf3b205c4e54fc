// Renders GLB files with three.js (an independent glTF renderer) in headless
// Chromium (Playwright, SwiftShader WebGL): each file's first camera, its
// KHR_lights_punctual lights, no tone mapping, sRGB output, no antialiasing,
// anisotropic texture filtering (the device's most),
// over a background colour given as display values. Writes OUT_DIR/<name>.png
// for each FILE.glb and prints one JSON line per file: {"file", "png"}.
//
// Usage: NODE_PATH=<node_modules> node scripts/render-gltf.mjs WxH R,G,B OUT_DIR FILE.glb...
// CHROMIUM names the browser (default /usr/bin/chromium).
import { createRequire } from 'module';
import { readFile, writeFile } from 'fs/promises';
import path from 'path';

const require = createRequire(import.meta.url);
const { chromium } = require('playwright-core');
const threeRoot = path.resolve(path.dirname(require.resolve('three')), '..');

const [size, background, outDir, ...files] = process.argv.slice(2);
const [width, height] = size.split('x').map(Number);
const rgb = background.split(',').map(Number);

const page_html = `<!doctype html><html><body style="margin:0">
<script type="importmap">{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}</script>
<script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
window.renderGlb = async (url, width, height, rgb) => {
  const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height);
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  renderer.toneMapping = THREE.NoToneMapping;
  document.body.appendChild(renderer.domElement);
  const gltf = await new GLTFLoader().loadAsync(url);
  // Anisotropic filtering where the device has it: minified textures
  // averaged over their footprint, not blurred to an isotropic mip.
  const anisotropy = renderer.capabilities.getMaxAnisotropy();
  gltf.scene.traverse((o) => {
    if (!o.isMesh) return;
    for (const value of Object.values(o.material)) if (value && value.isTexture) value.anisotropy = anisotropy;
  });
  const scene = new THREE.Scene();
  scene.add(gltf.scene);
  scene.background = new THREE.Color().setRGB(rgb[0], rgb[1], rgb[2], THREE.SRGBColorSpace);
  const camera = gltf.cameras[0];
  camera.aspect = width / height;
  camera.updateProjectionMatrix();
  if (window.debug) {
    const kinds = [];
    scene.traverse((o) => kinds.push(o.type + (o.isLight ? ':' + o.intensity.toFixed(2) + '@' + o.getWorldPosition(new THREE.Vector3()).toArray().map(v=>v.toFixed(2)) : '')));
    console.error('objects', kinds.join(' '), 'camera', camera.getWorldPosition(new THREE.Vector3()).toArray());
  }
  renderer.render(scene, camera);
  const data = renderer.domElement.toDataURL('image/png');
  renderer.dispose();
  renderer.domElement.remove();
  return data;
};
window.ready = true;
window.debug = DEBUG;
</script></body></html>`;

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
});
try {
  const page = await browser.newPage();
  page.on('console', (m) => { if (m.type() === 'error') console.error('page:', m.text()); });
  page.on('pageerror', (e) => console.error('page error:', e.message));
  await page.route('http://phongmix.test/**', async (route) => {
    const url = new URL(route.request().url());
    if (url.pathname === '/index.html') {
      return route.fulfill({ contentType: 'text/html', body: page_html.replace('DEBUG', process.env.RENDER_DEBUG ? 'true' : 'false') });
    }
    if (url.pathname.startsWith('/three/')) {
      const file = path.join(threeRoot, url.pathname.slice('/three/'.length));
      return route.fulfill({ contentType: 'text/javascript', body: await readFile(file) });
    }
    if (url.pathname.startsWith('/file/')) {
      const file = files[Number(url.pathname.slice('/file/'.length))];
      return route.fulfill({ contentType: 'model/gltf-binary', body: await readFile(file) });
    }
    return route.fulfill({ status: 404, body: 'not found' });
  });
  await page.goto('http://phongmix.test/index.html');
  await page.waitForFunction(() => window.ready === true);
  for (const [index, file] of files.entries()) {
    const url = `http://phongmix.test/file/${index}`;
    const data = await page.evaluate(({ url, width, height, rgb }) => window.renderGlb(url, width, height, rgb), { url, width, height, rgb });
    const png = path.join(outDir, path.basename(file, '.glb') + '.png');
    await writeFile(png, Buffer.from(data.split(',')[1], 'base64'));
    console.log(JSON.stringify({ file, png }));
  }
} finally {
  await browser.close();
}
