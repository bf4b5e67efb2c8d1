// tauguard_viz during a lockstep run of the real processes (DDS domain 141): a client written
// with @foxglove/ws-protocol connects, finds every DDS topic advertised with its IDL (omgidl,
// cdr) and the derived channels in Foxglove's JSON schemas, subscribes to joint_state,
// contact_pairs and the scene, decodes the CDR against the advertised IDL with
// @foxglove/omgidl-serialization and finds the values `tauguard record` saw (read back with
// @mcap/core); the scene and transforms validate against Foxglove's published JSON schemas
// (ajv), each scene's pair lines are the points of the contact_pairs sample it names. Rate caps: the client gets the DDS topics
// at --raw-rate (100 Hz of a lockstep run several times faster) and the derived channels at
// --rate, and the viewer's own counts of what it sent, decimated and dropped for it agree. A
// second viewer (--raw-rate 0: every sample) has a stalled client: it is skipped once its send
// buffer is full (frames dropped, none decimated), and the lockstep run does not notice.
// Usage: node test_viz_live.js BUILD_DIR SOURCE_DIR WORK_DIR
'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('node:fs');
const path = require('node:path');
const { spawnSync } = require('node:child_process');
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
const kRawRate = 100;  // --raw-rate of the DDS topics [Hz]
const kRecordRate = 50;  // the second recorder's --max-rate joint_state [Hz]
const scene = path.join(source, 'config/scenes/exp2.yaml');
// An obstacle source of its own (wall clock): a sphere beside the left hand, a table.
const obstacleScene = path.join(source, 'tests/apps/viz/data/live.obstacles.yaml');
const urdf = path.join(source, 'config/robots/justin19.urdf');
const kTopics = ['joint_state', 'torque_command', 'contact_pairs', 'task_target',
  'controller_status', 'latency_report', 'robot_description', 'collision_description',
  'controller_description', 'obstacles'];

const procs = new Processes(bin, work);
const got = { channels: null, byTopic: new Map(), arrivals: new Map(), stamps: new Map() };
let bridgeCode;

test.before(async () => {
  const rec = procs.start('record', 'tauguard', ['record', '--out', path.join(work, 'live.mcap'),
    '--domain', kDomain]);
  // A second recorder with a rate cap on joint_state (tauguard record --max-rate).
  const recCapped = procs.start('record_capped', 'tauguard', ['record', '--out',
    path.join(work, 'capped.mcap'), '--max-rate', `joint_state=${kRecordRate}`, '--domain', kDomain]);
  const viz = procs.start('viz', 'tauguard_viz', ['--port', '0', '--domain', kDomain,
    '--robot', 'justin19', '--rate', String(kRate), '--raw-rate', String(kRawRate)]);
  // The stalled client's viewer forwards every sample (--raw-rate 0): ~16 KB contact_pairs at
  // the lockstep rate fill any send buffer within the run.
  const vizStall = procs.start('viz_stall', 'tauguard_viz', ['--port', '0', '--domain', kDomain,
    '--robot', 'justin19', '--rate', String(kRate), '--raw-rate', '0']);
  const port = (await procs.waitForOutput(viz, /listening on port (\d+)/))[1];
  const stallPort = (await procs.waitForOutput(vizStall, /listening on port (\d+)/))[1];
  const client = new FoxgloveClient({
    ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
  });
  got.client = client;
  client.on('serverInfo', (info) => { got.clientId = info.metadata?.client_id; });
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
  client.on('message', ({ subscriptionId, timestamp, data }) => {
    const ch = subscribed.get(subscriptionId);
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength).slice();
    if (!got.byTopic.has(ch.topic)) {
      got.byTopic.set(ch.topic, []); got.arrivals.set(ch.topic, []); got.stamps.set(ch.topic, []);
    }
    got.byTopic.get(ch.topic).push(bytes);
    got.arrivals.get(ch.topic).push(process.hrtime.bigint());
    got.stamps.get(ch.topic).push(timestamp);  // the viewer's receipt (log time) [ns]
  });
  // A stalled viewer: subscribes to every channel, then never reads its socket again. The
  // other client, the recorder and the lockstep run must not notice it.
  const stalled = new WebSocket(`ws://127.0.0.1:${stallPort}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  await new Promise((resolve, reject) => {
    stalled.on('error', reject);
    stalled.on('message', (data, isBinary) => {
      if (isBinary) return;
      const m = JSON.parse(data.toString());
      if (m.op === 'serverInfo') got.stalledId = m.metadata?.client_id;
      if (m.op !== 'advertise') return;
      stalled.send(JSON.stringify({ op: 'subscribe',
        subscriptions: m.channels.map((c, i) => ({ id: i, channelId: c.id })) }));
      stalled._socket.pause();
      resolve();
    });
  });
  got.stalled = stalled;
  procs.start('obstacles', 'tauguard', ['obstacles', '--scene', obstacleScene,
    '--domain', kDomain]);
  procs.start('collision_server', 'tauguard_collision_server', ['--robot', 'justin19',
    '--domain', kDomain]);
  procs.start('controller', 'tauguard_controller', ['--robot', urdf, '--scene', scene,
    '--lockstep', '--status-every', '1', '--domain', kDomain]);
  // The recorder has the collision server's contact_pairs (its discovery of that writer once
  // came after a 4 s run: nothing of the topic recorded).
  await procs.waitForOutput(rec, /record: contact_pairs: [1-9]/);
  await procs.waitForOutput(recCapped, /record: contact_pairs: [1-9]/);
  await procs.waitForOutput(rec, /record: obstacles: [1-9]/);
  // The bridge starts once its 6 joint_state readers matched: collision server, controller,
  // the two recorders and the two viewers.
  const bridge = procs.start('sim_bridge', 'tauguard_sim_bridge', ['--robot', urdf, '--q0',
    sceneQ0(scene), '--lockstep', '--steps', String(kSteps), '--wait-subscribers', '6',
    '--domain', kDomain]);
  bridgeCode = await bridge.exited;
  // The last samples in flight reach the recorder and the viewer; then everything stops.
  await new Promise((resolve) => setTimeout(resolve, 500));
  client.close();
  stalled.terminate();
  await procs.stopAll();
  got.recordCode = await rec.exited;
  got.recordCappedCode = await recCapped.exited;
});

test.after(async () => { await procs.stopAll(); });

/// The viewer's per-client counts from its log (the line each client gets when it leaves or the
/// viewer stops): client id -> topic -> {sent, decimated, dropped, bytes, max_rate_hz}.
function clientCounts(name) {
  const text = fs.readFileSync(path.join(work, `${name}.log`), 'utf8');
  const out = new Map();
  for (const m of text.matchAll(/viz: client (\d+) (?:left|still connected at the stop) after [\d.]+ s \([^)]*\): (\{.*\})$/gm))
    out.set(m[1], JSON.parse(m[2]));
  return out;
}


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
    // The client gets --raw-rate of the stream (a lockstep run is several times faster): every
    // sample it got that the recorder also has is equal (above), and the recorder (a deep
    // best-effort reader) has nearly all of them.
    assert.ok(live.size >= 10, `${topic}: ${live.size} samples live`);
    assert.ok(same >= 0.9 * live.size, `${topic}: ${same} of the ${live.size} live samples recorded`);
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
  // Pair lines: each scene names the contact_pairs sample it drew (the pairs entity's metadata,
  // bridge session / state seq); where this client or the recorder has that sample, the lines
  // are exactly its pairs' points, in order. The client gets only --raw-rate of the samples and
  // the recorder may lose some on a loaded machine: scenes of a sample neither has are skipped,
  // but most must be checked.
  const decode = decoderOf(got.channels.find((c) => c.topic === 'contact_pairs'));
  const samples = new Map();
  const key = (v) => `${v.header.bridge_id}/${v.header.seq}`;
  for (const b of got.byTopic.get('contact_pairs')) { const v = decode(b); samples.set(key(v), v); }
  const { reader, close } = await openMcap(path.join(work, 'live.mcap'));
  try {
    const decs = decoders(reader);
    for await (const m of reader.readMessages({ topics: ['contact_pairs'] })) {
      const v = decoderFor(reader, decs, m.channelId)(m.data);
      samples.set(key(v), v);
    }
  } finally {
    close();
  }
  let segments = 0, checked = 0, named = 0, environmentSegments = 0;
  for (const s of scenes) {
    const pe = s.entities.find((e) => e.id === 'pairs');
    const lines = pe.lines[0];
    assert.equal(lines.type, 2);
    assert.equal(lines.colors.length, lines.points.length);
    const source = pe.metadata.find((m) => m.key === 'contact_pairs')?.value;
    if (source === undefined) continue;
    ++named;
    const v = samples.get(source);
    if (!v) continue;
    ++checked;
    // The self pairs, then the environment pairs (robot - obstacle).
    const all = [...v.pairs.slice(0, v.n), ...v.environment.slice(0, v.n_environment).map((e) => e.pair)];
    assert.equal(lines.points.length, 2 * all.length,
      `scene of ${source}: ${lines.points.length / 2} lines, ${v.n} + ${v.n_environment} pairs`);
    all.forEach((p, i) => {
      const a = lines.points[2 * i], b = lines.points[2 * i + 1];
      assert.deepEqual([a.x, a.y, a.z], Array.from(p.point_a), `${source} pair ${i} a`);
      assert.deepEqual([b.x, b.y, b.z], Array.from(p.point_b), `${source} pair ${i} b`);
      ++segments;
    });
    environmentSegments += v.n_environment;
  }
  assert.ok(checked >= 0.5 * named && checked > 0, `${checked} of ${named} scenes checked`);
  assert.ok(segments > 0, 'no pair line drawn (the hands start 0.25 m apart: pairs in range)');
  console.log(`pair lines checked: ${segments}, of them ${environmentSegments} robot-obstacle`);
  assert.ok(environmentSegments > 0, 'no robot-obstacle pair line (the sphere is in reach)');
  // The obstacles as tests/apps/viz/data/live.obstacles.yaml gives them: the sphere (r 0.05 m)
  // and the table (a swept rectangle, half extents 0.25 x 0.5 m, r 0.01 m, at (0.75, 0, 0.8)), as a
  // lozenge: the slab over its rectangle, a cylinder along each edge, a sphere at each corner.
  const drawn = scenes.map((s) => s.entities.find((e) => e.id === 'obstacles')).filter((e) => e);
  assert.equal(drawn.length, scenes.length, 'a scene without its obstacles entity');
  const withBoth = drawn.filter((e) => e.spheres.length === 5 && e.cubes.length === 1 &&
    e.cylinders.length === 4);
  assert.ok(withBoth.length > 0, 'no scene drew the source\'s two obstacles');
  for (const e of withBoth) {
    const near = (x, y) => Math.abs(x - y) < 1e-9;
    const big = e.spheres.filter((s) => near(s.size.x, 0.1));
    assert.equal(big.length, 1, JSON.stringify(e.spheres.map((s) => s.size)));
    const sp = big[0].size, cube = e.cubes[0];
    assert.ok(near(sp.x, 0.1) && near(sp.y, 0.1) && near(sp.z, 0.1), JSON.stringify(sp));
    const c = big[0].pose.position;
    assert.ok(near(c.x, 0.65) && near(c.y, 0.276) && near(c.z, 1.11), JSON.stringify(c));
    assert.ok(near(cube.size.x, 0.5) && near(cube.size.y, 1.0) && near(cube.size.z, 0.02),
      JSON.stringify(cube.size));
    const p = cube.pose.position;
    assert.ok(near(p.x, 0.75) && near(p.y, 0) && near(p.z, 0.8), JSON.stringify(p));
    // The rounded edges: corner spheres and edge cylinders of the table's radius, 0.01 m.
    const corners = e.spheres.filter((s) => near(s.size.x, 0.02));
    assert.equal(corners.length, 4, JSON.stringify(e.spheres.map((s) => s.size)));
    for (const s of corners) {
      const q = s.pose.position;
      assert.ok(near(Math.abs(q.x - 0.75), 0.25) && near(Math.abs(q.y), 0.5) && near(q.z, 0.8),
        JSON.stringify(q));
    }
    assert.ok(e.cylinders.every((y) => near(y.size.x, 0.02)), JSON.stringify(e.cylinders));
  }
  // Some pairs are active (coloured by the controller's activation, not grey).
  assert.ok(scenes.some((s) => s.entities.find((e) => e.id === 'pairs').lines[0].colors
    .some((c) => c.r !== c.g)), 'no pair coloured by an activation');
});

test('every channel keeps its rate cap per client; the viewer\'s counts are what the client got', async () => {
  for (const topic of ['/scene', '/tf', '/tauguard/status']) {
    const t = got.arrivals.get(topic) ?? [];
    assert.ok(t.length >= 5, `${topic}: ${t.length}`);
    const seconds = Number(t.at(-1) - t[0]) / 1e9;
    const rate = (t.length - 1) / seconds;
    // The bound is enforced on the server's send times; arrival jitter can only bunch frames
    // that were sent at least 1/rate apart, never raise the mean rate above the bound.
    assert.ok(rate <= kRate * 1.05, `${topic}: ${rate.toFixed(1)} Hz > ${kRate}`);
  }
  const counts = clientCounts('viz').get(got.clientId);
  assert.ok(counts, `no counts of client ${got.clientId} in viz.log`);
  for (const topic of ['joint_state', 'contact_pairs']) {
    // The cap schedules on the samples' source time: the states' own stamps (the bridge's clock,
    // which every sample of the state carries) are spaced as the slots, n samples spanning at
    // least (n - 1.25) / rate.
    const decode = decoderOf(got.channels.find((c) => c.topic === topic));
    const stamps = (got.byTopic.get(topic) ?? []).map((b) => decode(b).header.stamp_ns)
      .sort((x, y) => (x < y ? -1 : x > y ? 1 : 0));
    const t = got.stamps.get(topic) ?? [];
    assert.ok(stamps.length >= 10, `${topic}: ${stamps.length} frames`);
    const first = stamps[0], last = stamps.at(-1);
    const span = Number(last - first) / 1e9;
    const rate = (stamps.length - 1.25) / span;
    assert.ok(rate <= kRawRate * 1.05, `${topic}: ${rate.toFixed(1)} Hz > --raw-rate ${kRawRate}`);
    // And not much less: the capped rate, or all samples where the stream was slower (the
    // recorder's samples of that span of states); generous (half) for a loaded machine.
    const { reader, close } = await openMcap(path.join(work, 'live.mcap'));
    let rec = 0;
    try {
      const decs = decoders(reader);
      for await (const m of reader.readMessages({ topics: [topic] })) {
        const s = decoderFor(reader, decs, m.channelId)(m.data).header.stamp_ns;
        if (s >= first && s <= last) ++rec;
      }
    } finally {
      close();
    }
    const expected = Math.min(kRawRate * span, rec);
    assert.ok(stamps.length >= 0.5 * expected,
      `${topic}: ${stamps.length} frames in ${span.toFixed(2)} s of states, expected about ${expected.toFixed(0)}`);
    // The viewer's own counts for this client: what it sent is what arrived (one TCP stream, the
    // run ended before the client left); the stream outpaced the cap, so samples were decimated.
    const c = counts[topic];
    assert.ok(c, `${topic} in client ${got.clientId}'s counts`);
    assert.equal(c.sent, t.length, `${topic}: sent ${c.sent}, received ${t.length}`);
    assert.equal(c.max_rate_hz, kRawRate);
    assert.ok(c.decimated > 0, `${topic}: nothing decimated (${JSON.stringify(c)})`);
  }
});

test('a stalled client is skipped (dropped, never waited for) and the lockstep run completes', () => {
  const counts = clientCounts('viz_stall').get(got.stalledId);
  assert.ok(counts, `no counts of client ${got.stalledId} in viz_stall.log`);
  for (const topic of kTopics) {
    const c = counts[topic];
    assert.ok(c, `${topic} in the stalled client's counts`);
    // --raw-rate 0: every sample is sent or dropped, none decimated.
    assert.equal(c.decimated, 0, `${topic}: ${JSON.stringify(c)}`);
    assert.equal(c.max_rate_hz, 0);
  }
  // Its send buffer filled: the large, frequent streams were dropped for it from then on.
  for (const topic of ['joint_state', 'contact_pairs'])
    assert.ok(counts[topic].dropped > 0, `${topic}: ${JSON.stringify(counts[topic])}`);
  // Meanwhile the run went on: the bridge ran all its lockstep steps (the first test) and the
  // recorder, another reader of the same streams, has nearly all states (the CDR test).
  assert.equal(bridgeCode, 0);
});

test('the status channel has the plots\' and alarms\' fields', () => {
  const text = (b) => new TextDecoder().decode(b);
  const st = got.byTopic.get('/tauguard/status').map((b) => JSON.parse(text(b)));
  const last = st.at(-1);
  assert.equal(last.joints.length, 19);
  assert.equal(last.tau.length, 19);
  assert.ok(st.some((s) => s.n_pairs > 0 && s.min_distance > 0 && s.activations.length > 0));
  assert.equal(typeof last.alarms.safe_torque, 'boolean');
  // The viewer's clients, this one among them with its subscriptions.
  const me = last.viz_clients.find((c) => String(c.id) === got.clientId);
  assert.ok(me, `client ${got.clientId} in ${JSON.stringify(last.viz_clients)}`);
  assert.ok(me.channels.joint_state, JSON.stringify(me));
});

test('tauguard record --max-rate: the capped topic at the cap, the others complete', async () => {
  assert.equal(got.recordCappedCode, 0, procs.log('record_capped'));
  const stampsOf = async (file, topic) => {
    const { reader, close } = await openMcap(path.join(work, file));
    const out = [];
    try {
      const decs = decoders(reader);
      for await (const m of reader.readMessages({ topics: [topic] }))
        out.push(decoderFor(reader, decs, m.channelId)(m.data).header.stamp_ns);
    } finally {
      close();
    }
    return out.sort((x, y) => (x < y ? -1 : x > y ? 1 : 0));
  };
  const full = await stampsOf('live.mcap', 'joint_state');
  const capped = await stampsOf('capped.mcap', 'joint_state');
  assert.ok(capped.length >= 10, `${capped.length} capped states`);
  const span = Number(capped.at(-1) - capped[0]) / 1e9;
  // On the states' source time: n samples span at least (n - 1.25) / rate.
  assert.ok((capped.length - 1.25) / span <= kRecordRate * 1.05,
    `${capped.length} states in ${span.toFixed(2)} s > ${kRecordRate} Hz`);
  const inSpan = full.filter((x) => x >= capped[0] && x <= capped.at(-1)).length;
  assert.ok(capped.length >= 0.5 * Math.min(kRecordRate * span, inSpan),
    `${capped.length} capped states of ${inSpan} in ${span.toFixed(2)} s`);
  // The other topics are not capped: torque_command as complete as in the full recording
  // (both best-effort readers of the same samples).
  const fullCmd = await stampsOf('live.mcap', 'torque_command');
  const cappedCmd = await stampsOf('capped.mcap', 'torque_command');
  assert.ok(cappedCmd.length >= 0.9 * fullCmd.length, `${cappedCmd.length} of ${fullCmd.length}`);
  assert.match(procs.log('record_capped'), /joint_state: \d+ samples left out by --max-rate 50 Hz/);
});

test('tauguard bench recording --file: per-topic counts and size are the file\'s', async () => {
  const file = path.join(work, 'live.mcap');
  const r = spawnSync(path.join(bin, 'tauguard'), ['bench', 'recording', '--file', file, '--json',
    '--trial-mb', '1'], { encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  const j = JSON.parse(r.stdout);
  assert.equal(j.file_bytes, fs.statSync(file).size);
  const { reader, close } = await openMcap(file);
  const counts = new Map();
  try {
    for await (const m of reader.readMessages()) {
      const t = reader.channelsById.get(m.channelId).topic;
      counts.set(t, (counts.get(t) ?? 0) + 1);
    }
  } finally {
    close();
  }
  assert.equal(j.messages, [...counts.values()].reduce((a, b) => a + b, 0));
  for (const t of j.topics) assert.equal(t.messages, counts.get(t.topic), t.topic);
  assert.ok(j.mb_per_min > 0 && j.trials.length > 0);
  assert.equal(j.goal_met, j.mb_per_min < j.goal_mb_per_min);
});
