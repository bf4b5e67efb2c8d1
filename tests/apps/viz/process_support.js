// Starting tauguard's processes from the JavaScript tests: logs kept in the work folder, every
// process stopped (SIGINT, then SIGKILL after 10 s) at the end, lines of standard output
// awaited without sleeping.
'use strict';
const fs = require('node:fs');
const path = require('node:path');
const { spawn } = require('node:child_process');

class Processes {
  constructor(bin, work) {
    this.bin = bin;
    this.work = work;
    this.children = [];
  }
  /// Starts build/<exe> with \p args; its stdout and stderr go to work/<name>.log.
  start(name, exe, args) {
    const log = fs.openSync(path.join(this.work, `${name}.log`), 'w');
    const child = spawn(path.join(this.bin, exe), args, { stdio: ['ignore', 'pipe', log] });
    child.name = name;
    child.stdoutText = '';
    child.exited = new Promise((resolve) => child.on('exit', (code, signal) => {
      fs.closeSync(log);
      resolve(code ?? signal);
    }));
    child.stdout.on('data', (d) => { child.stdoutText += d; });
    this.children.push(child);
    return child;
  }
  /// Resolves with the first match of \p re in the child's standard output.
  waitForOutput(child, re, timeoutMs = 120000) {
    return new Promise((resolve, reject) => {
      const check = () => {
        const m = child.stdoutText.match(re);
        if (m) { cleanup(); resolve(m); }
      };
      const timer = setTimeout(() => { cleanup(); reject(new Error(`${child.name}: no ${re} in ${timeoutMs} ms`)); }, timeoutMs);
      const onExit = () => { cleanup(); reject(new Error(`${child.name} exited before printing ${re}:\n${this.log(child.name)}`)); };
      const cleanup = () => { clearTimeout(timer); child.stdout.off('data', check); child.off('exit', onExit); };
      child.stdout.on('data', check);
      child.on('exit', onExit);
      check();
    });
  }
  log(name) {
    try { return fs.readFileSync(path.join(this.work, `${name}.log`), 'utf8').slice(-3000); } catch { return ''; }
  }
  async stop(child) {
    if (child.exitCode !== null || child.signalCode !== null) return child.exited;
    child.kill('SIGINT');
    const timer = setTimeout(() => child.kill('SIGKILL'), 10000);
    const r = await child.exited;
    clearTimeout(timer);
    return r;
  }
  async stopAll() {
    for (const c of [...this.children].reverse()) await this.stop(c);
  }
}

/// A scene's q0 as the comma-separated list sim_bridge --q0 takes.
function sceneQ0(sceneFile) {
  const text = fs.readFileSync(sceneFile, 'utf8');
  const m = text.match(/^q0:\s*\[([^\]]*)\]/m);
  if (!m) throw new Error(`${sceneFile}: no q0`);
  return m[1].split(',').map((s) => s.trim()).filter((s) => s).join(',');
}

module.exports = { Processes, sceneQ0 };
