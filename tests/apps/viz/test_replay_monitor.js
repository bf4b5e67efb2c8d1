// Issue 15: a recording replayed into the monitor gives the same per-second table as the live run.
// `tauguard demo --insecure` runs the system on domain 145 with its monitor (--json: one row a second, kept
// in monitor.log) and writes run.mcap; `tauguard replay run.mcap` republishes it at its recorded
// pace on domain 146 into a second `tauguard_monitor --json`. Both tables are compared with the
// table computed from the recording, and with each other:
//  - exact: every latency_report a replayed row shows (process, cycles, overruns, losses, each
//    stage's count and p50/p99/max) and every controller row (pairs, min distance, r_sec) is a
//    sample of the recording, bit for bit (the replay republishes the recorded bytes; %.17g
//    round-trips a double); so is every live row's report, except before the recorder matched
//    the writer or after it closed (volatile durability). The live and the replayed
//    tables show the same recorded reports, except at most three per process: a row shows the
//    newest report of its second, so a report followed by the next one within the same second of
//    one monitor's clock (or while it was starved) is shown by the other monitor only.
//  - within a tolerance: the per-second counts (torque_command: the commands a row counted;
//    joint_state, contact_pairs, controller_status: the rate times the row's interval). A
//    monitor's seconds start at its own start, so each table is placed on the recording's time by
//    the offset that fits it best (1 ms grid). The replayed table against the log times (the
//    recorder's receipt, the pace replay keeps); the live table against the publish times (the
//    writers' stamps, which the live monitor receives a few ms later), its first and last second
//    with samples left out (when each of its readers matched; the stop). Asserted on the running
//    sums (compareCounts): within 0.1 s of samples + 2 % (replay) and 0.3 s + 5 % (live); the
//    worst row and sum differences are printed (an idle machine: replay rows within 4 samples).
//    Best effort on loopback may drop a few samples, so no total is asserted exact.
// Usage: node test_replay_monitor.js BUILD_DIR WORK_DIR DOMAIN (uses DOMAIN and DOMAIN + 1)
'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('node:fs');
const path = require('node:path');
const { spawnSync } = require('node:child_process');
const { openMcap, decoders, decoderFor } = require('./mcap_support.js');
const { Processes } = require('./process_support.js');

const [build, workArg, domainArg] = process.argv.slice(2);
const domain = Number(domainArg);
const work = path.join(workArg, 'replay_monitor');
const out = path.join(work, 'demo');
const tauguard = path.join(build, 'tauguard');
const kRateTopics = ['joint_state', 'contact_pairs', 'controller_status'];

/// The JSON rows of a monitor's output (other lines: its log).
function tableOf(text) {
  return text.split('\n').filter((l) => l.startsWith('{')).map((l) => JSON.parse(l));
}

/// Per row: [t_prev, t] of the monitor's clock and the samples of each topic it took then.
function countsOf(rows) {
  let prev = 0;
  return rows.map((r) => {
    const c = { from: prev, to: r.t, torque_command: r.law_faults.commands };
    for (const topic of kRateTopics) c[topic] = Math.round(r.rates[topic] * (r.t - prev));
    prev = r.t;
    return c;
  });
}

/// A latency_report as a monitor row shows it (the age and silence are the monitor's own).
function reportKey(p) {
  return JSON.stringify([p.process, p.cycles, p.overruns, p.samples_lost, p.samples_invalid,
    p.samples_foreign, p.stages.map((s) => [s.name, s.count, s.p50_us, s.p99_us, s.max_us])]);
}

/// A fixed-size char array of the IDL (decoded as character codes) as a string.
function text(chars) {
  if (typeof chars === 'string') return chars;
  let s = '';
  for (const c of Object.values(chars)) { if (c === 0) break; s += String.fromCharCode(c); }
  return s;
}

/// The recording: per topic the log times (the recorder's receipt, the pace the replay keeps)
/// and the publish times (the writers' source stamps, what the live monitor's receipt follows),
/// in s from the first message; the report and status keys.
async function readRecording(file) {
  const { reader, close } = await openMcap(file);
  const decs = decoders(reader);
  const times = new Map();
  const published = new Map();
  let firstPublished = null;
  const reports = new Set();
  const statuses = new Set();
  let first = null;
  try {
    for await (const m of reader.readMessages()) {
      const topic = reader.channelsById.get(m.channelId).topic;
      if (first === null) first = m.logTime;
      if (firstPublished === null) firstPublished = m.publishTime;
      if (!times.has(topic)) { times.set(topic, []); published.set(topic, []); }
      times.get(topic).push(Number(m.logTime - first) * 1e-9);
      published.get(topic).push(Number(m.publishTime - firstPublished) * 1e-9);
      if (topic === 'latency_report') {
        const r = decoderFor(reader, decs, m.channelId)(m.data);
        const stages = Array.from(r.stages).slice(0, r.n_stages).map((s) => ({
          name: text(s.name), count: Number(s.count), p50_us: s.p50_us, p99_us: s.p99_us,
          max_us: s.max_us,
        }));
        reports.add(reportKey({
          process: text(r.process), cycles: Number(r.cycles), overruns: Number(r.overruns),
          samples_lost: Number(r.samples_lost), samples_invalid: Number(r.samples_invalid),
          samples_foreign: Number(r.samples_foreign), stages,
        }));
      } else if (topic === 'controller_status') {
        const s = decoderFor(reader, decs, m.channelId)(m.data);
        statuses.add(JSON.stringify([Number(s.n_pairs), s.min_distance, s.r_sec]));
      }
    }
  } finally {
    close();
  }
  for (const t of [...times.values(), ...published.values()]) t.sort((a, b) => a - b);
  return { times, published, reports, statuses };
}

/// Samples with time in [a, b) of a sorted array.
function countIn(sorted, a, b) {
  const lower = (x) => {
    let lo = 0, hi = sorted.length;
    while (lo < hi) { const mid = (lo + hi) >> 1; if (sorted[mid] < x) lo = mid + 1; else hi = mid; }
    return lo;
  };
  return lower(b) - lower(a);
}

/// The offset (recording time = monitor time - offset) that fits the torque_command counts best.
function fitOffset(counts, times) {
  const cmd = times.get('torque_command');
  const span = counts[counts.length - 1].to + 5;
  let best = { offset: 0, error: Infinity };
  for (let off = -span; off <= span; off += 0.001) {
    let e = 0;
    for (const c of counts) e += Math.abs(c.torque_command - countIn(cmd, c.from - off, c.to - off));
    if (e < best.error) best = { offset: off, error: e };
  }
  return best.offset;
}

/// Every row's counts against the recording's in the same window; returns the rows compared.
/// Each row's counts against the recording's in the same window, with the offset that fits best.
/// Asserted on the running sums from the first compared row: a monitor starved for a while counts
/// the samples it could not take in one row in the next (a per-row figure moves by the starved
/// time's samples, the running sum by those of the delay only), so the bound is a delay:
/// |sum - recording's sum| <= delay_s x the topic's mean rate + share x recording's sum.
/// \p interiorOnly: only rows whose neighbours carry commands too (the live monitor's first
/// second with samples depends on when each of its readers matched, its last on the stop).
function compareCounts(name, counts, times, delay_s, share, interiorOnly) {
  const off = fitOffset(counts, times);
  let compared = 0, worstRow = 0, worstSum = 0;
  const busy = (i) => i >= 0 && i < counts.length && counts[i].torque_command > 0;
  const sums = new Map();
  counts.forEach((c, i) => {
    if (interiorOnly && !(busy(i - 1) && busy(i + 1))) return;
    for (const topic of ['torque_command', ...kRateTopics]) {
      const t = times.get(topic);
      const rate = t.length / (t[t.length - 1] - t[0]);
      const expected = countIn(t, c.from - off, c.to - off);
      const sum = sums.get(topic) ?? { seen: 0, expected: 0 };
      sum.seen += c[topic];
      sum.expected += expected;
      sums.set(topic, sum);
      worstRow = Math.max(worstRow, Math.abs(c[topic] - expected));
      worstSum = Math.max(worstSum, Math.abs(sum.seen - sum.expected));
      assert.ok(Math.abs(sum.seen - sum.expected) <= delay_s * rate + share * sum.expected,
        `${name} up to row t=${c.to.toFixed(3)} ${topic}: ${sum.seen} samples, the recording ` +
        `has ${sum.expected} up to ${(c.to - off).toFixed(3)} s (this row: ${c[topic]} against ` +
        `${expected})`);
    }
    if (c.torque_command > 0) ++compared;
  });
  return { compared, offset: off, worstRow, worstSum };
}

let live = [];
let replayed = [];
let rec;
test.before(async () => {
  fs.rmSync(work, { recursive: true, force: true });
  fs.mkdirSync(work, { recursive: true });
  // --insecure: what is tested is the replay, and the processes do not recover from Fast DDS
  // 2.9's stalled security handshake yet (a secured demo waited 63 s for its subscribers once and
  // ran out of time: test_viz_demo_mcap, 2026-12-16). The replay and its monitor are plain too.
  const demo = spawnSync(tauguard, ['demo', '--duration', '6', '--domain', String(domain),
    '--out', out, '--json', '--insecure'], { encoding: 'utf8', timeout: 600000 });
  assert.equal(demo.status, 0, demo.stderr);
  live = tableOf(fs.readFileSync(path.join(out, 'monitor.log'), 'utf8'));
  // The replay into a monitor of its own: the monitor first, the replay waits for its reader.
  const procs = new Processes(build, work);
  try {
    const mon = procs.start('monitor', 'tauguard_monitor', ['--json', '--domain',
      String(domain + 1)]);
    const rep = spawnSync(tauguard, ['replay', path.join(out, 'run.mcap'), '--wait-subscribers',
      '1', '--domain', String(domain + 1)], { encoding: 'utf8', timeout: 300000 });
    assert.equal(rep.status, 0, rep.stderr);
    // Two more rows: the last replayed second is complete in the table.
    const rowsNow = tableOf(mon.stdoutText).length;
    await procs.waitForOutput(mon, new RegExp(`^(?:.*\\n){${rowsNow + 2}}`));
    await procs.stop(mon);
    replayed = tableOf(mon.stdoutText);
  } finally {
    await procs.stopAll();
  }
  rec = await readRecording(path.join(out, 'run.mcap'));
});

test('the replayed and the live table count what the recording holds, second by second', () => {
  assert.ok(live.length >= 6, `${live.length} live rows`);
  // The live monitor against the writers' stamps, the replayed one against the recorder's receipt.
  const r = compareCounts('replay', countsOf(replayed), rec.times, 0.1, 0.02, false);
  const l = compareCounts('live', countsOf(live), rec.published, 0.3, 0.05, true);
  // Six seconds of commands: every replayed row with commands, and at least three interior live
  // rows, compared.
  assert.ok(l.compared >= 3 && r.compared >= 5, `rows with commands: live ${l.compared}, ` +
    `replay ${r.compared}`);
  console.log(`# rows with commands: replay ${r.compared} (offset ${r.offset.toFixed(3)} s, ` +
    `worst difference: row ${r.worstRow}, running sum ${r.worstSum} samples), live ` +
    `${l.compared} (offset ${l.offset.toFixed(3)} s, row ${l.worstRow}, sum ${l.worstSum})`);
});

test('every report and controller row is a recorded sample, and both tables show the same', () => {
  // The replayed table shows recorded samples only. The live monitor may show a report the
  // recorder never saw (latency_report is reliable, but volatile): one published before the
  // recorder's reader matched its writer (the secured handshake can take seconds) or after the
  // recording closed; so a live row's unrecorded report of a process comes before every recorded
  // one of that process or after them all. Controller status is best effort: the live rows are
  // not required to be recorded samples.
  const shown = (name, rows, live) => {
    const byProcess = new Map();
    const unrecorded = new Map();  // process -> row indices
    rows.forEach((row, i) => {
      for (const p of row.processes) {
        const key = reportKey(p);
        if (!byProcess.has(p.process)) {
          byProcess.set(p.process, { keys: new Set(), rows: [] });
          unrecorded.set(p.process, []);
        }
        if (!rec.reports.has(key)) {
          assert.ok(live, `${name} row ${i} shows a report not in the recording: ${key}`);
          unrecorded.get(p.process).push(i);
          continue;
        }
        byProcess.get(p.process).keys.add(key);
        byProcess.get(p.process).rows.push(i);
      }
      if (row.controller && !live) {
        const c = row.controller;
        assert.ok(rec.statuses.has(JSON.stringify([c.n_pairs, c.min_distance, c.r_sec])),
          `${name} row ${i}: a controller row not in the recording: ${JSON.stringify(c)}`);
      }
    });
    for (const [process, idx] of unrecorded) {
      const recorded = byProcess.get(process).rows;
      for (const i of idx)
        assert.ok(recorded.length === 0 || i < recorded[0] || i > recorded[recorded.length - 1],
          `${name} row ${i}: a ${process} report between recorded ones is not in the recording`);
      if (idx.length) console.log(`# ${name}: ${process} reports before/after the recording in ` +
        `${idx.length} row(s)`);
    }
    return new Map([...byProcess].map(([k, v]) => [k, v.keys]));
  };
  const a = shown('live', live, true);
  const b = shown('replay', replayed, false);
  for (const process of ['sim_bridge', 'collision_server', 'controller']) {
    assert.ok(a.has(process) && b.has(process), `${process}: not in both tables`);
    const onlyLive = [...a.get(process)].filter((k) => !b.get(process).has(k));
    const onlyReplay = [...b.get(process)].filter((k) => !a.get(process).has(k));
    const common = a.get(process).size - onlyLive.length;
    assert.ok(common >= 4, `${process}: ${common} reports in both tables`);
    assert.ok(onlyLive.length <= 3 && onlyReplay.length <= 3,
      `${process}: ${onlyLive.length} reports only live, ${onlyReplay.length} only replayed`);
    console.log(`# ${process}: ${common} reports in both tables, ${onlyLive.length} only live, ` +
      `${onlyReplay.length} only replayed`);
  }
});
