// tauguard_viz during a lockstep run of the real processes (DDS domain 141): a client written
// with @foxglove/ws-protocol connects, finds every DDS topic advertised with its IDL (omgidl,
// cdr) and the derived channels in Foxglove's JSON schemas, subscribes to joint_state,
// contact_pairs and the scene, decodes the CDR against the advertised IDL with
// @foxglove/omgidl-serialization and finds the values `tauguard record` saw (read back with
// @mcap/core); the scene and transforms validate against Foxglove's published JSON schemas
// (ajv), the pair lines are the contact_pairs points, and the derived channels keep their rate
// bound while a second, stalled client is connected.
// Usage: node test_viz_live.js BUILD_DIR SOURCE_DIR WORK_DIR
'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('node:fs');
const path = require('node:path');
const WebSocket = require('ws');
const { FoxgloveClient } = require('@foxglove/ws-protocol');
const { parseIDL } = require('@foxglove/omgidl-parser');
const { MessageReader } = require('@foxglove/omgidl-serialization');
const Ajv = require('ajv');
const { openMcap, decoders, decoderFor } = require('./mcap_support.js');
const { Processes, sceneQ0 } = require('./process_support.js');

const [bin, source, workRoot] = process.argv.slice(2);
const work = path.join(workRoot, 'live');
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const kDomain = '141';
const kSteps = 1500;
const kRate = 20;  // --rate of the derived channels [Hz]
const scene = path.join(source, 'config/scenes/exp2.yaml');
const urdf = path.join(source, 'config/robots/justin19.urdf');
const kTopics = ['joint_state', 'torque_command', 'contact_pairs', 'task_target',
  'controller_status', 'latency_report', 'robot_description', 'collision_description',
  'controller_description'];

const procs = new Processes(bin, work);
const got = { channels: null, byTopic: new Map(), arrivals: new Map() };
let bridgeCode;

test.before(async () => {
  const rec = procs.start('record', 'tauguard', ['record', '--out', path.join(work, 'live.mcap'),
    '--domain', kDomain]);
  const viz = procs.start('viz', 'tauguard_viz', ['--port', '0', '--domain', kDomain,
    '--robot', 'justin19', '--rate', String(kRate)]);
  const port = (await procs.waitForOutput(viz, /listening on port (\d+)/))[1];
  const client = new FoxgloveClient({
    ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
  });
  got.client = client;
  const subscribed = new Map();  // subscription id -> channel
  await new Promise((resolve, reject) => {
    client.on('error', reject);
    client.on('advertise', (channels) => {
      got.channels = channels;
      for (const topic of ['joint_state', 'contact_pairs', '/scene', '/tf', '/tauguard/status']) {
        const ch = channels.find((c) => c.topic === topic);
        if (!ch) { reject(new Error(`${topic} not advertised`)); return; }
        subscribed.set(client.subscribe(ch.id), ch);
      }
      resolve();
    });
  });
  client.on('message', ({ subscriptionId, data }) => {
    const ch = subscribed.get(subscriptionId);
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength).slice();
    if (!got.byTopic.has(ch.topic)) { got.byTopic.set(ch.topic, []); got.arrivals.set(ch.topic, []); }
    got.byTopic.get(ch.topic).push(bytes);
    got.arrivals.get(ch.topic).push(process.hrtime.bigint());
  });
  // A stalled viewer: subscribes to every channel, then never reads its socket again. The
  // other client, the recorder and the lockstep run must not notice it.
  const stalled = new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  await new Promise((resolve, reject) => {
    stalled.on('error', reject);
    stalled.on('message', (data, isBinary) => {
      if (isBinary) return;
      const m = JSON.parse(data.toString());
      if (m.op !== 'advertise') return;
      stalled.send(JSON.stringify({ op: 'subscribe',
        subscriptions: m.channels.map((c, i) => ({ id: i, channelId: c.id })) }));
      stalled._socket.pause();
      resolve();
    });
  });
  got.stalled = stalled;
  procs.start('collision_server', 'tauguard_collision_server', ['--robot', 'justin19',
    '--domain', kDomain]);
  procs.start('controller', 'tauguard_controller', ['--robot', urdf, '--scene', scene,
    '--lockstep', '--status-every', '1', '--domain', kDomain]);
  // The recorder has the collision server's contact_pairs (its discovery of that writer once
  // came after a 4 s run: nothing of the topic recorded).
  await procs.waitForOutput(rec, /record: contact_pairs: [1-9]/);
  // The bridge starts once its 4 joint_state readers matched: collision server, controller,
  // the recorder and the viewer.
  const bridge = procs.start('sim_bridge', 'tauguard_sim_bridge', ['--robot', urdf, '--q0',
    sceneQ0(scene), '--lockstep', '--steps', String(kSteps), '--wait-subscribers', '4',
    '--domain', kDomain]);
  bridgeCode = await bridge.exited;
  // The last samples in flight reach the recorder and the viewer; then everything stops.
  await new Promise((resolve) => setTimeout(resolve, 500));
  client.close();
  stalled.terminate();
  await procs.stopAll();
  got.recordCode = await rec.exited;
});

test.after(async () => { await procs.stopAll(); });

function decoderOf(channel) {
  assert.equal(channel.schemaEncoding, 'omgidl', channel.topic);
  assert.equal(channel.encoding, 'cdr', channel.topic);
  const reader = new MessageReader(channel.schemaName, parseIDL(channel.schema));
  return (bytes) => reader.readMessage(bytes);
}

test('the lockstep run completed and the recording closed', () => {
  assert.equal(bridgeCode, 0, procs.log('sim_bridge'));
  assert.equal(got.recordCode, 0, procs.log('record'));
});

test('every DDS topic is advertised with its IDL, the derived channels with JSON schemas', () => {
  const topics = got.channels.map((c) => c.topic);
  for (const t of kTopics) assert.ok(topics.includes(t), `${t} in ${topics}`);
  for (const c of got.channels.filter((ch) => kTopics.includes(ch.topic))) {
    decoderOf(c);  // the advertised IDL parses and names the type
    assert.match(c.schemaName, /^tauguard::msg::/);
  }
  const derived = Object.fromEntries(got.channels.filter((c) => c.encoding === 'json')
    .map((c) => [c.topic, c]));
  assert.equal(derived['/tf'].schemaName, 'foxglove.FrameTransforms');
  assert.equal(derived['/scene'].schemaName, 'foxglove.SceneUpdate');
  for (const c of Object.values(derived)) {
    assert.equal(c.schemaEncoding, 'jsonschema');
    JSON.parse(c.schema);
  }
});

test('joint_state and contact_pairs over the WebSocket equal what the recorder saw', async () => {
  const { reader, close } = await openMcap(path.join(work, 'live.mcap'));
  const decs = decoders(reader);
  const recorded = new Map();  // topic -> key -> decoded
  const key = (v) => `${v.header.bridge_id}/${v.header.seq}`;
  try {
    for await (const m of reader.readMessages({ topics: ['joint_state', 'contact_pairs'] })) {
      const topic = reader.channelsById.get(m.channelId).topic;
      const v = decoderFor(reader, decs, m.channelId)(m.data);
      if (!recorded.has(topic)) recorded.set(topic, new Map());
      recorded.get(topic).set(key(v), v);
    }
  } finally {
    close();
  }
  for (const topic of ['joint_state', 'contact_pairs']) {
    const decode = decoderOf(got.channels.find((c) => c.topic === topic));
    const live = new Map();
    for (const bytes of got.byTopic.get(topic) ?? []) {
      const v = decode(bytes);
      live.set(key(v), v);
    }
    const rec = recorded.get(topic);
    assert.ok(rec && rec.size >= 0.9 * kSteps, `${topic}: ${rec?.size} recorded`);
    let same = 0;
    for (const [k, v] of live) {
      if (!rec.has(k)) continue;
      assert.deepEqual(v, rec.get(k), `${topic} ${k}`);
      ++same;
    }
    // Both are best-effort readers of the same samples (each loses some on a loaded machine:
    // 86 % in common was seen beside other DDS tests): every sample both saw is equal (above),
    // and at least half of them were seen by both.
    assert.ok(same >= 0.5 * rec.size, `${topic}: ${same} of ${rec.size} seen live and recorded`);
  }
  const js = [...recorded.get('joint_state').values()];
  assert.ok(js.some((v) => v.n === 19 && v.q.some((x) => x !== 0)));
});

test('scene and transforms validate against Foxglove\'s schemas; pair lines are the pairs', async () => {
  const ajv = new Ajv({ strict: false, allErrors: true });
  const schemaOf = (t) => JSON.parse(got.channels.find((c) => c.topic === t).schema);
  const vScene = ajv.compile(schemaOf('/scene'));
  const vTf = ajv.compile(schemaOf('/tf'));
  const text = (b) => new TextDecoder().decode(b);
  const scenes = (got.byTopic.get('/scene') ?? []).map((b) => JSON.parse(text(b)));
  const tfs = (got.byTopic.get('/tf') ?? []).map((b) => JSON.parse(text(b)));
  assert.ok(scenes.length >= 5, `${scenes.length} scene updates`);
  assert.ok(tfs.length >= 5, `${tfs.length} transforms`);
  for (const s of scenes) assert.ok(vScene(s), JSON.stringify(vScene.errors));
  for (const t of tfs) assert.ok(vTf(t), JSON.stringify(vTf.errors));
  // Every link of the URDF has a transform.
  const links = [...fs.readFileSync(urdf, 'utf8').matchAll(/<link\s+name="([^"]+)"/g)].map((m) => m[1]);
  assert.deepEqual(tfs.at(-1).transforms.map((t) => t.child_frame_id).sort(), links.sort());
  // The volumes: justin19's collision model, every update the same count of primitives.
  const vol = scenes.at(-1).entities.find((e) => e.id === 'volumes');
  const prims = vol.spheres.length + vol.cylinders.length + vol.cubes.length + vol.triangles.length;
  assert.ok(prims > 10, `${prims} primitives`);
  // Pair lines: each segment's end points are those of a pair of a contact_pairs sample seen by
  // this client or by the recorder. The client alone is not enough: a client past its send
  // buffer bound is skipped (docs/viz.md), and a later scene may draw a sample it was not sent.
  const decode = decoderOf(got.channels.find((c) => c.topic === 'contact_pairs'));
  const pairPoints = new Set();
  const r = (p) => Array.from(p, (x) => x.toFixed(9)).join(",");
  const addPairs = (v) => {
    for (let i = 0; i < v.n; ++i) pairPoints.add(`${r(v.pairs[i].point_a)}|${r(v.pairs[i].point_b)}`);
  };
  for (const b of got.byTopic.get('contact_pairs')) addPairs(decode(b));
  const { reader, close } = await openMcap(path.join(work, 'live.mcap'));
  try {
    const decs = decoders(reader);
    for await (const m of reader.readMessages({ topics: ['contact_pairs'] }))
      addPairs(decoderFor(reader, decs, m.channelId)(m.data));
  } finally {
    close();
  }
  let segments = 0;
  for (const s of scenes) {
    const lines = s.entities.find((e) => e.id === 'pairs').lines[0];
    assert.equal(lines.type, 2);
    assert.equal(lines.colors.length, lines.points.length);
    for (let i = 0; i + 1 < lines.points.length; i += 2) {
      const a = lines.points[i], b = lines.points[i + 1];
      const k = `${r([a.x, a.y, a.z])}|${r([b.x, b.y, b.z])}`;
      assert.ok(pairPoints.has(k), `a pair line ${k} that no contact_pairs sample has`);
      ++segments;
    }
  }
  assert.ok(segments > 0, 'no pair line drawn (the hands start 0.25 m apart: pairs in range)');
  // Some pairs are active (coloured by the controller's activation, not grey).
  assert.ok(scenes.some((s) => s.entities.find((e) => e.id === 'pairs').lines[0].colors
    .some((c) => c.r !== c.g)), 'no pair coloured by an activation');
});

test('the derived channels keep their rate bound per client', () => {
  for (const topic of ['/scene', '/tf', '/tauguard/status']) {
    const t = got.arrivals.get(topic) ?? [];
    assert.ok(t.length >= 5, `${topic}: ${t.length}`);
    const seconds = Number(t.at(-1) - t[0]) / 1e9;
    const rate = (t.length - 1) / seconds;
    // The bound is enforced on the server's send times; arrival jitter can only bunch frames
    // that were sent at least 1/rate apart, never raise the mean rate above the bound.
    assert.ok(rate <= kRate * 1.05, `${topic}: ${rate.toFixed(1)} Hz > ${kRate}`);
  }
  // Raw topics are forwarded as they arrive, to this client although another one stalled (the
  // stalled one's frames are dropped once its send buffer is full). This client has the same
  // 4 MB bound: with contact_pairs at ~16 KB and 1 kHz, a loaded CI-like run skipped it for a
  // while (1242 of 1500 states), so half is asked, not all.
  const js = got.byTopic.get('joint_state').length;
  assert.ok(js >= 0.5 * kSteps, `joint_state is forwarded as it arrives: ${js}`);
});

test('the status channel has the plots\' and alarms\' fields', () => {
  const text = (b) => new TextDecoder().decode(b);
  const st = got.byTopic.get('/tauguard/status').map((b) => JSON.parse(text(b)));
  const last = st.at(-1);
  assert.equal(last.joints.length, 19);
  assert.equal(last.tau.length, 19);
  assert.ok(st.some((s) => s.n_pairs > 0 && s.min_distance > 0 && s.activations.length > 0));
  assert.equal(typeof last.alarms.safe_torque, 'boolean');
});
