// tauguard demo's run.mcap read with the reference reader (@mcap/core): every topic a channel
// with its IDL schema (omgidl) and CDR messages, the summary's statistics equal to what is read,
// the index used to seek (a time window read through the chunk index is exactly the window of
// the full read), every message decoded with the omgidl libraries, and the torques of every
// torque_command equal to run.csv's. Then `tauguard record --compression lz4` of a replay of it.
// Usage: node test_demo_mcap.js TAUGUARD_BINARY WORK_DIR DOMAIN REPLAY_DOMAIN
'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('node:fs');
const path = require('node:path');
const { spawnSync, spawn } = require('node:child_process');
const { openMcap, decoders, decoderFor } = require('./mcap_support.js');

const [tauguard, work, domainArg, replayDomainArg] = process.argv.slice(2);
const domain = Number(domainArg);
// The replay runs on a domain of its own: 141-143 belong to the other viz tests, which ctest
// may run at the same time (a bridge of test_viz_live's once appeared in this recording).
const replayDomain = Number(replayDomainArg);
const out = path.join(work, 'demo');
const kTopics = ['joint_state', 'torque_command', 'contact_pairs', 'task_target',
  'controller_status', 'latency_report', 'robot_description', 'collision_description',
  'controller_description', 'obstacles'];

/// run.csv as rows of strings keyed by column name.
function readCsv(file) {
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
  const head = lines[0].split(',');
  return lines.slice(1).map((l) => {
    const cells = l.split(',');
    const row = {};
    head.forEach((h, i) => { row[h] = cells[i]; });
    return row;
  });
}

let demoRun;
test.before(() => {
  fs.rmSync(out, { recursive: true, force: true });
  demoRun = spawnSync(tauguard, ['demo', '--duration', '3', '--domain', String(domain),
    '--out', out, '--json'], { encoding: 'utf8', timeout: 600000 });
});

test('demo writes run.mcap beside run.csv', () => {
  assert.equal(demoRun.status, 0, demoRun.stderr);
  assert.ok(fs.existsSync(path.join(out, 'run.mcap')));
  const summary = JSON.parse(demoRun.stdout);
  assert.ok(summary.files.includes('run.mcap'), demoRun.stdout);
});

test('channels, schemas, statistics and seeking through the index', async () => {
  const { reader, close } = await openMcap(path.join(out, 'run.mcap'));
  try {
    const topics = [...reader.channelsById.values()].map((c) => c.topic).sort();
    assert.deepEqual(topics, [...kTopics].sort());
    for (const ch of reader.channelsById.values()) {
      assert.equal(ch.messageEncoding, 'cdr', ch.topic);
      const schema = reader.schemasById.get(ch.schemaId);
      assert.equal(schema.encoding, 'omgidl', ch.topic);
      assert.match(schema.name, /^tauguard::msg::/);
    }
    assert.ok(reader.chunkIndexes.length >= 2, `${reader.chunkIndexes.length} chunks`);
    const all = [];
    for await (const m of reader.readMessages()) all.push(m);
    assert.equal(BigInt(all.length), reader.statistics.messageCount);
    const perChannel = new Map();
    for (const m of all) perChannel.set(m.channelId, (perChannel.get(m.channelId) ?? 0n) + 1n);
    for (const [id, n] of reader.statistics.channelMessageCounts)
      assert.equal(perChannel.get(id) ?? 0n, n, reader.channelsById.get(id).topic);
    // Seek: a window in the middle, read through the chunk and message indexes.
    const start = reader.statistics.messageStartTime;
    const end = reader.statistics.messageEndTime;
    const a = start + (end - start) / 3n;
    const b = start + (2n * (end - start)) / 3n;
    const windowed = [];
    for await (const m of reader.readMessages({ startTime: a, endTime: b })) windowed.push(m);
    const expected = all.filter((m) => m.logTime >= a && m.logTime <= b);
    assert.ok(expected.length > 100, `${expected.length} messages in the window`);
    const key = (m) => `${m.channelId}/${m.sequence}/${m.logTime}`;
    assert.deepEqual(windowed.map(key).sort(), expected.map(key).sort());
    // Every message decodes against its advertised IDL.
    const decs = decoders(reader);
    for (const m of all) decoderFor(reader, decs, m.channelId)(m.data);
  } finally {
    close();
  }
});

test('the torques in run.mcap equal those in run.csv', async () => {
  const { reader, close } = await openMcap(path.join(out, 'run.mcap'));
  const decs = decoders(reader);
  const summary = JSON.parse(demoRun.stdout);
  const period = summary.period_s;
  assert.ok(period > 0, demoRun.stdout);
  const byT = new Map();  // "%.4f" of seq * period -> tau (the newest session, first per seq)
  let session = null;
  try {
    const cmdChannel = [...reader.channelsById.values()].find((c) => c.topic === 'torque_command');
    const decode = decoderFor(reader, decs, cmdChannel.id);
    for await (const m of reader.readMessages({ topics: ['torque_command'] })) {
      const c = decode(m.data);
      if (session !== c.header.bridge_id) { byT.clear(); session = c.header.bridge_id; }
      const t = (Number(c.header.seq) * period).toFixed(4);
      if (!byT.has(t)) byT.set(t, Array.from(c.tau).slice(0, c.n));
    }
  } finally {
    close();
  }
  const rows = readCsv(path.join(out, 'run.csv'));
  const tauCols = Object.keys(rows[0]).filter((k) => k.startsWith('tau_') &&
    !k.startsWith('tau_sec'));
  let compared = 0;
  for (const r of rows) {
    if (r[tauCols[0]] === '') continue;  // a cycle without a command
    const tau = byT.get(r.t);
    assert.ok(tau, `t=${r.t}: a command in run.csv, none in run.mcap`);
    assert.equal(tau.length, tauCols.length);
    tauCols.forEach((col, k) => {
      const csv = Number(r[col]);
      // run.csv prints 6 significant digits.
      assert.ok(Math.abs(tau[k] - csv) <= 5e-6 * Math.max(1e-3, Math.abs(tau[k])) + 1e-12,
        `t=${r.t} ${col}: mcap ${tau[k]} csv ${r[col]}`);
    });
    ++compared;
  }
  // Every cycle of run.csv with a command was compared (a loaded machine leaves some cycles
  // without one: run.csv's own business, not the recording's).
  assert.ok(compared > 1000, `${compared} of ${rows.length} rows had a command`);
});

test('replay of run.mcap recorded again with lz4 gives the same messages', async () => {
  const again = path.join(work, 'again.mcap');
  fs.rmSync(again, { force: true });
  // The recorder first: replay waits for its joint_state reader.
  const rec = spawn(tauguard, ['record', '--out', again, '--compression', 'lz4',
    '--topics', 'joint_state,torque_command', '--domain', String(replayDomain)],
  { stdio: ['ignore', 'ignore', 'pipe'] });
  let recErr = '';
  rec.stderr.on('data', (d) => { recErr += d; });
  const rep = spawnSync(tauguard, ['replay', path.join(out, 'run.mcap'), '--topics',
    'joint_state,torque_command', '--wait-subscribers', '1', '--domain', String(replayDomain)],
  { encoding: 'utf8', timeout: 300000 });
  assert.equal(rep.status, 0, rep.stderr);
  // Best effort samples still in flight are given a moment by the recorder's own stop.
  const done = new Promise((resolve) => rec.on('exit', (code) => resolve(code)));
  setTimeout(() => rec.kill('SIGINT'), 1000);
  assert.equal(await done, 0, recErr);
  const first = await openMcap(path.join(out, 'run.mcap'));
  const second = await openMcap(again);
  try {
    assert.equal(second.reader.chunkIndexes[0].compression, 'lz4');
    const seqs = async ({ reader }, topic) => {
      const decs = decoders(reader);
      const ch = [...reader.channelsById.values()].find((c) => c.topic === topic);
      const decode = decoderFor(reader, decs, ch.id);
      const s = new Map();
      for await (const m of reader.readMessages({ topics: [topic] })) {
        const v = decode(m.data);
        s.set(`${v.header.bridge_id}/${v.header.seq}`, Buffer.from(m.data).toString('hex'));
      }
      return s;
    };
    for (const topic of ['joint_state', 'torque_command']) {
      const a = await seqs(first, topic);
      const b = await seqs(second, topic);
      let same = 0;
      for (const [k, v] of b) { assert.equal(v, a.get(k), `${topic} ${k}`); ++same; }
      // Real-time replay on loopback: best effort may drop a few, never alter one.
      assert.ok(same >= 0.9 * a.size, `${topic}: ${same} of ${a.size} replayed`);
    }
  } finally {
    first.close();
    second.close();
  }
});
