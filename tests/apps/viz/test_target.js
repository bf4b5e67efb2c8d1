// tauguard target (DDS domain 143): usage errors name what is wrong (a link that is not the
// controller's Cartesian task link, a quaternion that is not of unit norm, a missing position);
// a target sent while `tauguard record` runs is in the recording as the TaskTarget the command
// line said (read back with @mcap/core and decoded against the IDL).
// Usage: node test_target.js BUILD_DIR WORK_DIR
'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('node:fs');
const path = require('node:path');
const { spawnSync } = require('node:child_process');
const { openMcap, decoders, decoderFor } = require('./mcap_support.js');
const { Processes } = require('./process_support.js');

const [bin, workRoot] = process.argv.slice(2);
const work = path.join(workRoot, 'target');
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const tauguard = path.join(bin, 'tauguard');
const run = (args) => spawnSync(tauguard, ['target', ...args], { encoding: 'utf8', timeout: 300000 });

test('usage errors name the problem and exit 2', () => {
  let r = run(['--link', 'left_tcp', '--position', '0.5,0,1', '--domain', '143']);
  assert.equal(r.status, 2, r.stderr);
  assert.match(r.stderr, /right_tcp/);
  r = run(['--link', 'right_tcp', '--position', '0.5,0,1', '--orientation', '1,1,0,0']);
  assert.equal(r.status, 2, r.stderr);
  assert.match(r.stderr, /unit quaternion/);
  r = run(['--link', 'right_tcp']);
  assert.equal(r.status, 2, r.stderr);
  assert.match(r.stderr, /--position is required/);
  r = run(['--link', 'right_tcp', '--position', '1,2']);
  assert.equal(r.status, 2, r.stderr);
  assert.equal(run(['--help']).status, 0);
});

test('the target sent is the one recorded', async () => {
  const procs = new Processes(bin, work);
  const file = path.join(work, 'target.mcap');
  const rec = procs.start('record', 'tauguard', ['record', '--out', file, '--topics', 'task_target',
    '--domain', '143']);
  try {
    // Returns once the recorder's reliable reader matched and acknowledged the sample.
    const r = run(['--link', 'right_tcp', '--position', '0.45,-0.25,1.05', '--orientation',
      '0,1,0,0', '--stiffness-translational', '300', '--domain', '143']);
    assert.equal(r.status, 0, r.stderr);
  } finally {
    await procs.stopAll();
  }
  assert.equal(await rec.exited, 0, procs.log('record'));
  const { reader, close } = await openMcap(file);
  try {
    const decs = decoders(reader);
    const targets = [];
    for await (const m of reader.readMessages({ topics: ['task_target'] }))
      targets.push(decoderFor(reader, decs, m.channelId)(m.data));
    assert.equal(targets.length, 1);
    const t = targets[0];
    assert.deepEqual(Array.from(t.position), [0.45, -0.25, 1.05]);
    assert.deepEqual(Array.from(t.orientation), [0, 1, 0, 0]);
    assert.equal(t.stiffness_translational, 300);
    assert.equal(t.stiffness_rotational, 0);  // <= 0: the configured value
    assert.ok(t.seq > 0n);
  } finally {
    close();
  }
});
