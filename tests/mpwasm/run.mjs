// Run a MicroPython script under the MicroPython WebAssembly port with the firmware on its filesystem.
//
//   node run.mjs <firmware_dir> <job_dir> [script]
//
// Every .py file of <firmware_dir> (and its boards/ package) is copied to /fw in the in-memory
// filesystem, every file of <job_dir> to /job; /job and /fw go on sys.path (so /job can hold
// stand-ins such as a fake machine.py), then /job/<script> (default job.py) runs with /job as the
// current directory. MicroPython's
// stdout goes to stdout; a Python exception prints its traceback to stderr and exits 1.
import fs from "node:fs";
import path from "node:path";
import { loadMicroPython } from "@micropython/micropython-webassembly-pyscript";

const [fwDir, jobDir, script = "job.py"] = process.argv.slice(2);
if (!fwDir || !jobDir) {
  console.error("usage: node run.mjs <firmware_dir> <job_dir> [script]");
  process.exit(2);
}

const mp = await loadMicroPython({
  heapsize: 8 * 1024 * 1024,
  stdout: (bytes) => process.stdout.write(bytes),
  linebuffer: false,
});

function copyTree(src, dst) {
  mp.FS.mkdir(dst);
  for (const entry of fs.readdirSync(src, { withFileTypes: true })) {
    const from = path.join(src, entry.name);
    if (entry.isDirectory()) {
      if (entry.name !== "__pycache__") copyTree(from, `${dst}/${entry.name}`);
    } else if (entry.isFile()) {
      mp.FS.writeFile(`${dst}/${entry.name}`, fs.readFileSync(from));
    }
  }
}

copyTree(path.resolve(fwDir), "/fw");
copyTree(path.resolve(jobDir), "/job");

try {
  mp.runPython(`import os, sys\nsys.path.insert(0, "/fw")\nsys.path.insert(0, "/job")\nos.chdir("/job")\n`);
  mp.runPython(fs.readFileSync(path.join(jobDir, script), "utf8"));
} catch (err) {
  if (err && err.name === "PythonError") {
    process.stderr.write(`${err.type}: ${err.message}\n`);
    process.exit(1);
  }
  throw err;
}
