// An emulated RP2040 (rp2040js) running a real MicroPython rp2 firmware image, driven in lockstep
// by hostsim (tinygl/hostsim/emupico.py) over stdin/stdout.
//
//   node emulator.mjs            (then framed messages on stdin; replies on stdout)
//
// Every message is: type (1 ASCII byte), payload length (u32 LE), payload. Times are emulated
// nanoseconds as f64 LE.
//   host -> emulator
//     J  JSON command: {"cmd":"boot", "bootrom":path, "image":path | "flash":path, "reply_cs":[pins]}
//                      {"cmd":"reset"} (core and peripherals restart, flash kept)
//                      {"cmd":"save_flash", "path":path}
//                      {"cmd":"where"} (a T note: the core's PC and whether it sleeps)
//     U  bytes the USB host sends to the CDC (queued; the device takes them as it arms its endpoint)
//     I  pin u8, level u8: what the board drives on a pin (0, 1; 2 = nothing: the pad's pull decides)
//     R  t f64: run until emulated time t, then answer D
//     S  miso u8: the reply to a Q
//   emulator -> host
//     C  t f64, bytes: the device wrote to its CDC
//     B  spi u8, sck_hz u32, t f64, bytes: MOSI bytes clocked out, no pin change between them
//     G  pin u8, state u8 (0 low, 1 high, 2 input, 3 pull-up, 4 pull-down, 5 bus keeper), t f64
//     Q  spi u8, sck_hz u32, t f64, mosi u8: a byte clocked while a "reply_cs" pin is low; the
//        host answers S with the byte its chip drives on MISO
//     D  t f64: the run reached its time
//     T  text: a note (logged by the host)
//
// Two gaps of rp2040js are filled here: its SSI ignores flash commands, so a W25Q16-like QSPI
// flash answers the boot ROM's program/erase/status/read commands while the ROM forces the chip
// select low through IO_QSPI (littlefs then works); and its SPI completes a transfer at once,
// which deadlocks MicroPython's DMA-driven SPI.write, so each frame completes after its data bits
// at the SCK rate the SPI's dividers give in emulated time.
import fs from "node:fs";
import { BasePeripheral, ConsoleLogger, LogLevel, RP2040, USBCDC } from "rp2040js";

console.log = (...args) => note(args.join(" "));   // stdout is the protocol
console.info = console.log;
console.warn = console.log;

const CYCLE_NS = 8;            // rp2040js's own Simulator: 125 MHz, one tick per cycle
const USB_BURST = 64;          // bytes handed to the CDC per OUT transfer, a full-speed packet
const FLASH_SIZE = 2 * 1024 * 1024;  // the Pico's W25Q16JV

// -- output -----------------------------------------------------------------------------------
let out = [];
function send(type, payload) {
  const head = Buffer.alloc(5);
  head.write(type, 0, "ascii");
  head.writeUInt32LE(payload.length, 1);
  out.push(head, payload);
}
function flush() {
  flushSpi();
  if (out.length) {
    const data = Buffer.concat(out);
    out = [];
    let off = 0;
    while (off < data.length) off += fs.writeSync(1, data, off);
  }
}
function note(text) {
  send("T", Buffer.from(String(text)));
}
function f64(t) {
  const b = Buffer.alloc(8);
  b.writeDoubleLE(t, 0);
  return b;
}

// -- input ------------------------------------------------------------------------------------
function readExactly(n) {
  const buf = Buffer.alloc(n);
  let off = 0;
  while (off < n) {
    let got;
    try {
      got = fs.readSync(0, buf, off, n - off, null);
    } catch (e) {
      if (e.code === "EAGAIN") continue;
      throw e;
    }
    if (got === 0) process.exit(0);   // the host went away
    off += got;
  }
  return buf;
}
function readMessage() {
  const head = readExactly(5);
  const n = head.readUInt32LE(1);
  return [String.fromCharCode(head[0]), n ? readExactly(n) : Buffer.alloc(0)];
}

// -- QSPI flash behind the SSI ------------------------------------------------------------------
class QspiFlash {
  constructor(mem) {
    this.mem = mem;
    this.wel = false;
    this.cmd = -1;
  }
  begin() {
    this.cmd = -1;
    this.n = 0;
    this.addr = 0;
  }
  end() {
    if ([0x02, 0x20, 0x52, 0xd8, 0x60, 0xc7].includes(this.cmd)) {
      if ((this.cmd === 0x60 || this.cmd === 0xc7) && this.wel) this.mem.fill(0xff, 0, FLASH_SIZE);
      this.wel = false;   // a program or erase ends the write enable (W25Q16JV 8.2.1)
    }
    this.cmd = -1;
  }
  byte(b) {
    if (this.cmd < 0) {
      this.cmd = b;
      this.n = 0;
      if (b === 0x06) this.wel = true;
      else if (b === 0x04) this.wel = false;
      return 0xff;
    }
    const i = this.n++;
    const cmd = this.cmd;
    if (cmd === 0x05) return this.wel ? 0x02 : 0x00;   // status 1: never busy (operations are instant)
    if (cmd === 0x35) return 0x02;                     // status 2: QE set
    if (cmd === 0x9f) return [0xef, 0x40, 0x15][i] ?? 0xff;
    if (cmd === 0x4b) return i < 4 ? 0xff : 0xe6 + i;  // unique id after 4 dummy bytes
    if (i < 3) {                                       // 24-bit address, most significant first
      this.addr = ((this.addr << 8) | b) & 0xffffff;
      if (i === 2) this.addressed();
      return 0xff;
    }
    if (cmd === 0x03 || (cmd === 0x0b && i > 3)) return this.mem[this.addr++ % FLASH_SIZE];
    if (cmd === 0x02 && this.wel) {                    // page program: AND into the page, wrapping
      const a = (this.addr & ~0xff) | ((this.addr + i - 3) & 0xff);
      this.mem[a % FLASH_SIZE] &= b;
    }
    return 0xff;
  }
  addressed() {
    const size = { 0x20: 4096, 0x52: 32768, 0xd8: 65536 }[this.cmd];
    if (size && this.wel) {
      const start = (this.addr & ~(size - 1)) % FLASH_SIZE;
      this.mem.fill(0xff, start, start + size);
    }
  }
}

const SSI_TXFLR = 0x20, SSI_RXFLR = 0x24, SSI_SR = 0x28, SSI_DR0 = 0x60;
const SR_TFNF = 0x02, SR_TFE = 0x04, SR_RFNE = 0x08;

// IO_QSPI: the pads' control registers. The boot ROM's flash routines drive the chip select by
// hand through SS's OUTOVER (2 = low, 3 = high) and clock bytes through the SSI meanwhile.
class IoQspi extends BasePeripheral {
  constructor(rp2040, name, onCs) {
    super(rp2040, name);
    this.ctrl = new Uint32Array(6);
    this.onCs = onCs;
  }
  readUint32(offset) {
    const pin = offset >> 3;
    if (pin < 6) return offset & 4 ? this.ctrl[pin] : 0;
    return 0;
  }
  writeUint32(offset, value) {
    const pin = offset >> 3;
    if (pin < 6 && offset & 4) {
      this.ctrl[pin] = value;
      if (pin === 1) this.onCs((value >> 8) & 3);
    }
  }
}

function attachFlash(mcu) {
  const flash = new QspiFlash(mcu.flash);
  const ssi = mcu.peripherals[0x18000];
  const rx = [];
  let manual = false;     // CS forced either way: the SSI's bytes are the ROM's, answered here
  let selected = false;   // CS forced low: the flash chip hears them
  mcu.peripherals[0x40018] = new IoQspi(mcu, "IO_QSPI_BASE", (outover) => {
    const low = outover === 2;
    if (low && !selected) flash.begin();
    if (!low && selected) flash.end();
    selected = low;
    manual = outover >= 2;
  });
  const read = ssi.readUint32.bind(ssi);
  const write = ssi.writeUint32.bind(ssi);
  ssi.readUint32 = (offset) => {
    if (!manual) return read(offset);
    if (offset === SSI_DR0) return rx.length ? rx.shift() : 0;
    if (offset === SSI_RXFLR) return rx.length;
    if (offset === SSI_TXFLR) return 0;
    if (offset === SSI_SR) return SR_TFNF | SR_TFE | (rx.length ? SR_RFNE : 0);
    return read(offset);
  };
  ssi.writeUint32 = (offset, value) => {
    if (manual && offset === SSI_DR0) rx.push(selected ? flash.byte(value & 0xff) : 0xff);
    else write(offset, value);
  };
}

// -- SPI: bytes to the host, completion after the frame's bits at SCK --------------------------
let spiBatch = null;   // {spi, hz, t, bytes[]}
function flushSpi() {
  if (!spiBatch) return;
  const b = spiBatch;
  spiBatch = null;
  const head = Buffer.alloc(13);
  head[0] = b.spi;
  head.writeUInt32LE(b.hz, 1);
  head.writeDoubleLE(b.t, 5);
  send("B", Buffer.concat([head, Buffer.from(b.bytes)]));
}

let replyCs = [];
function replyWanted(mcu) {
  for (const pin of replyCs) if (mcu.gpio[pin].value === 0) return true;
  return false;
}

function attachSpi(mcu, id) {
  const spi = mcu.spi[id];
  let rxValue = 0xff;
  const done = mcu.clock.createAlarm(() => spi.completeTransmit(rxValue));
  spi.onTransmit = (value) => {
    const hz = Math.round(spi.clockFrequency) || 1;
    const t = mcu.clock.nanos;
    if (replyWanted(mcu)) {
      const head = Buffer.alloc(14);
      head[0] = id;
      head.writeUInt32LE(hz, 1);
      head.writeDoubleLE(t, 5);
      head[13] = value & 0xff;
      send("Q", head);
      flush();
      const [type, payload] = readMessage();
      if (type !== "S") throw new Error(`expected S, got ${type}`);
      rxValue = payload[0];
    } else {
      rxValue = 0xff;
      if (!spiBatch || spiBatch.spi !== id || spiBatch.hz !== hz) {
        flushSpi();
        spiBatch = { spi: id, hz, t, bytes: [] };
      }
      spiBatch.bytes.push(value & 0xff);
      if (spiBatch.bytes.length >= 4096) flushSpi();
    }
    done.schedule((spi.dataBits * 1e9) / hz);
  };
}

// -- the chip ---------------------------------------------------------------------------------
let mcu = null;
let cdc = null;
let bootrom = null;
let image = null;            // the flash contents to start from
const usbQueue = [];         // Buffers the host sent, not yet taken by the device
let usbHead = 0;             // bytes of usbQueue[0] already taken

function topUpUsb() {
  if (!cdc || !cdc.initialized || !usbQueue.length || !cdc.txFIFO.empty) return;
  let n = 0;
  while (n < USB_BURST && usbQueue.length) {
    const buf = usbQueue[0];
    cdc.txFIFO.push(buf[usbHead++]);
    n++;
    if (usbHead >= buf.length) {
      usbQueue.shift();
      usbHead = 0;
    }
  }
  if (cdc.pendingReadSize != null) {
    const size = cdc.pendingReadSize;
    cdc.pendingReadSize = null;
    cdc.completeRead(size);
  }
}

function start(flashImage, startNs) {
  mcu = new RP2040();
  mcu.logger = new ConsoleLogger(LogLevel.Error, true);
  mcu.loadBootrom(bootrom);
  mcu.flash.set(flashImage.subarray(0, Math.min(flashImage.length, mcu.flash.length)));
  attachFlash(mcu);
  attachSpi(mcu, 0);
  attachSpi(mcu, 1);
  if (startNs) mcu.clock.tick(startNs);   // emulated time goes on across a reset
  for (const pin of mcu.gpio) {
    pin.addListener((state) => {
      applyInput(pin);
      flushSpi();
      const b = Buffer.alloc(10);
      b[0] = pin.index;
      b[1] = state;
      b.writeDoubleLE(mcu.clock.nanos, 2);
      send("G", b);
    });
  }
  for (const pin of inputs.keys()) applyInput(mcu.gpio[pin]);
  cdc = new USBCDC(mcu.usbCtrl);
  cdc.onDeviceConnected = () => note(`usb connected at ${mcu.clock.nanos / 1e6} ms`);
  cdc.onSerialData = (buffer) => {
    flushSpi();
    send("C", Buffer.concat([f64(mcu.clock.nanos), Buffer.from(buffer)]));
  };
  mcu.core.PC = 0x10000000;
}

const inputs = new Map();   // pin -> what the board drives (0, 1, 2 = nothing)

function applyInput(pin) {
  const drive = inputs.get(pin.index);
  if (drive === undefined) return;
  pin.setInputValue(drive === 2 ? pin.pullupEnabled : !!drive);
}

function runUntil(targetNs) {
  const core = mcu.core;
  const clock = mcu.clock;
  let i = 0;
  while (clock.nanos < targetNs) {
    if (core.waiting) {
      topUpUsb();
      if (!core.waiting) continue;
      const left = targetNs - clock.nanos;
      const alarm = clock.nextAlarm;   // sleep to the next alarm only: it may wake the core
      clock.tick(alarm ? Math.max(0, Math.min(alarm.nanos - clock.nanos, left)) : left);
    } else {
      clock.tick(core.executeInstruction() * CYCLE_NS);
      if ((++i & 255) === 0) topUpUsb();
    }
  }
  topUpUsb();
}

for (;;) {
  const [type, payload] = readMessage();
  if (type === "J") {
    const msg = JSON.parse(payload.toString());
    if (msg.cmd === "boot") {
      bootrom = new Uint32Array(new Uint8Array(fs.readFileSync(msg.bootrom)).buffer);
      image = new Uint8Array(fs.readFileSync(msg.flash || msg.image));
      replyCs = msg.reply_cs || [];
      start(image, 0);
    } else if (msg.cmd === "reset") {
      const t = mcu.clock.nanos;
      usbQueue.length = 0;
      usbHead = 0;
      start(mcu.flash.slice(0, FLASH_SIZE), t);
    } else if (msg.cmd === "where") {
      note(`pc=0x${mcu.core.PC.toString(16)} waiting=${mcu.core.waiting} t=${mcu.clock.nanos / 1e6} ms`);
    } else if (msg.cmd === "save_flash") {
      fs.writeFileSync(msg.path, mcu.flash.subarray(0, FLASH_SIZE));
    } else {
      note(`unknown command ${msg.cmd}`);
    }
  } else if (type === "U") {
    usbQueue.push(Buffer.from(payload));
  } else if (type === "I") {
    inputs.set(payload[0], payload[1]);
    if (mcu) applyInput(mcu.gpio[payload[0]]);
  } else if (type === "R") {
    runUntil(payload.readDoubleLE(0));
    send("D", f64(mcu.clock.nanos));
  } else {
    note(`unexpected message ${type}`);
  }
  flush();
}
