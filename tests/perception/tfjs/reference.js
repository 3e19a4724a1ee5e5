// TensorFlow.js reference for the LibTorch CenterNet (tests/perception/detector_reference_test).
// Usage: node reference.js MODEL_DIR INPUT.f32 HEIGHT WIDTH OUT_PREFIX
// INPUT.f32: the RGB image as float32 HxWx3 (0..255, little-endian). Writes OUT_PREFIX.keypoints.f32
// ([H/4, W/4, 80], NHWC as TFJS returns it) and OUT_PREFIX.wh.f32 ([H/4, W/4, 4]).
// Pure @tensorflow/tfjs has no file:// loader in node, so a small IOHandler reads the json and
// the shard from disk. The converter folded the three ResizeBilinear sizes to constants for a
// 512x512 input; for another size the handler rewrites them (H/16, H/8, H/4 by W/16, W/8, W/4)
// and the input placeholder's shape, which is what the original graph computed (2x the map).
'use strict';
const fs = require('fs');
const path = require('path');
const tf = require('@tensorflow/tfjs');

const RESIZE_SIZES = {
  'tower_0/CenternetHead/c5_upsample/up_sampling2d/mul': 16,
  'tower_0/CenternetHead/c4_upsample/up_sampling2d_1/mul': 8,
  'tower_0/CenternetHead/c3_upsample/up_sampling2d_2/mul': 4,
};

function toArrayBuffer(buf) {
  return buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength);
}

// Rewrites the int32 resize sizes inside a copy of the shard, walking the manifest's order.
function patchResizeSizes(specs, data, height, width) {
  const bytes = {float16: 2, float32: 4, int32: 4};
  const view = new DataView(data);
  let offset = 0;
  let patched = 0;
  for (const s of specs) {
    const count = s.shape.reduce((a, b) => a * b, 1);
    const dtype = s.quantization ? s.quantization.dtype : s.dtype;
    if (s.name in RESIZE_SIZES) {
      const stride = RESIZE_SIZES[s.name];
      view.setInt32(offset, height / stride, true);
      view.setInt32(offset + 4, width / stride, true);
      patched++;
    }
    offset += count * bytes[dtype];
  }
  if (patched !== 3) throw new Error(`found ${patched} of the 3 resize sizes`);
}

function fileHandler(modelDir, height, width) {
  return {
    load: async () => {
      const model = JSON.parse(fs.readFileSync(path.join(modelDir, 'centernet.json'), 'utf8'));
      const group = model.weightsManifest[0];
      const data = toArrayBuffer(fs.readFileSync(path.join(modelDir, group.paths[0])));
      patchResizeSizes(group.weights, data, height, width);
      for (const node of model.modelTopology.node) {
        if (node.op === 'Placeholder') {
          node.attr.shape.shape.dim = [1, height, width, 3].map((d) => ({size: String(d)}));
        }
      }
      return {
        modelTopology: model.modelTopology,
        weightSpecs: group.weights,
        weightData: data,
        format: model.format,
        generatedBy: model.generatedBy,
        convertedBy: model.convertedBy,
        signature: model.signature,
      };
    },
  };
}

async function main() {
  const [modelDir, inputPath, h, w, outPrefix] = process.argv.slice(2);
  if (!outPrefix) throw new Error('usage: node reference.js MODEL_DIR INPUT.f32 HEIGHT WIDTH OUT_PREFIX');
  const height = Number(h);
  const width = Number(w);
  await tf.setBackend('cpu');
  const model = await tf.loadGraphModel(fileHandler(modelDir, height, width));
  const raw = fs.readFileSync(inputPath);
  if (raw.length !== height * width * 3 * 4) throw new Error(`${inputPath}: ${raw.length} bytes, want ${height * width * 12}`);
  const pixels = new Float32Array(toArrayBuffer(raw));
  const input = tf.tensor4d(pixels, [1, height, width, 3]);
  const [keypoints, wh] = model.execute({'tower_0/images': input}, ['tower_0/keypoints', 'tower_0/wh']);
  fs.writeFileSync(`${outPrefix}.keypoints.f32`, Buffer.from((await keypoints.data()).buffer));
  fs.writeFileSync(`${outPrefix}.wh.f32`, Buffer.from((await wh.data()).buffer));
  console.log(`reference: keypoints ${keypoints.shape} max ${(await keypoints.max().data())[0]}, wh ${wh.shape}`);
}

main().catch((e) => {
  console.error(`reference.js: ${e.message}`);
  process.exit(1);
});
