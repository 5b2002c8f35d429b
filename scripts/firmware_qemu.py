#!/usr/bin/env python3
"""Runs a coopdyn firmware ELF under QEMU (mps2-an386, semihosting) and measures its stack.

    firmware_qemu.py ELF OUTPUT [--nm NM] [--qemu QEMU]

The firmware's semihosting output goes to OUTPUT. The firmware is built with cortex-m-rt's
`paint-stack` feature: the reset handler fills `_stack_end .. _stack_start` with 0xcccccccc before
`main`. QEMU starts halted with its gdbstub on a Unix socket; this script (a minimal GDB remote
protocol client, no gdb needed) sets a breakpoint on the firmware's `exit_after_loop`, lets it run,
and when it stops there (the loop done), reads the stack region and reports the high-water mark:
the lowest word no longer holding the paint, as bytes below `_stack_start`. Then the firmware
continues to its semihosting exit, whose code is this script's exit code (1 if the stack could not
be measured). Prints `stack: N bytes ...` on stdout.
"""

import argparse
import os
import re
import socket
import subprocess
import sys
import tempfile
import time

PAINT = 0xCCCCCCCC
CHUNK = 1024  # bytes per memory read (QEMU's packets hold 4096 characters)


def symbols(nm, elf):
    out = subprocess.run([nm, elf], check=True, capture_output=True, text=True).stdout
    syms = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3:
            syms.setdefault(parts[2], []).append((int(parts[0], 16), parts[1]))
    return syms


class Rsp:
    """GDB remote serial protocol over a socket, acknowledged mode."""

    def __init__(self, sock):
        self.sock = sock
        self.buf = b""

    def _byte(self):
        while not self.buf:
            data = self.sock.recv(65536)
            if not data:
                raise EOFError("gdbstub closed the connection")
            self.buf += data
        b, self.buf = self.buf[:1], self.buf[1:]
        return b

    def send(self, payload):
        body = payload.encode()
        packet = b"$" + body + b"#" + b"%02x" % (sum(body) & 0xFF)
        while True:
            self.sock.sendall(packet)
            ack = self._byte()
            while ack not in (b"+", b"-"):
                ack = self._byte()
            if ack == b"+":
                return

    def recv(self):
        while self._byte() != b"$":
            pass
        body = b""
        while (b := self._byte()) != b"#":
            body += b
        self._byte(), self._byte()  # checksum (the socket is reliable)
        self.sock.sendall(b"+")
        return body.decode()

    def ask(self, payload):
        self.send(payload)
        return self.recv()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("elf")
    ap.add_argument("output")
    ap.add_argument("--nm", default="nm")
    ap.add_argument("--qemu", default="qemu-system-arm")
    args = ap.parse_args()

    syms = symbols(args.nm, args.elf)
    stack_end = syms["_stack_end"][0][0]
    stack_start = syms["_stack_start"][0][0]
    stops = [a for name, v in syms.items() if "exit_after_loop" in name for a, t in v if t in "tT"]
    if len(stops) != 1:
        sys.exit(f"error: expected one `exit_after_loop` in {args.elf}, found {len(stops)}")
    stop = stops[0] & ~1  # Thumb bit

    with tempfile.TemporaryDirectory() as tmp, open(args.output, "w") as out:
        sock_path = os.path.join(tmp, "gdb.sock")
        qemu = subprocess.Popen(
            [
                args.qemu, "-machine", "mps2-an386", "-nographic", "-monitor", "none",
                "-serial", "none", "-semihosting-config", "enable=on,target=native",
                "-gdb", f"unix:{sock_path},server=on,wait=off", "-S", "-kernel", args.elf,
            ],
            stdout=out,
        )
        try:
            sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            for _ in range(200):
                try:
                    sock.connect(sock_path)
                    break
                except (FileNotFoundError, ConnectionRefusedError):
                    if qemu.poll() is not None:
                        sys.exit(f"error: QEMU exited with {qemu.returncode} before its gdbstub")
                    time.sleep(0.05)
            else:
                sys.exit("error: QEMU's gdbstub did not come up")
            rsp = Rsp(sock)
            if rsp.ask(f"Z0,{stop:x},2") != "OK":
                sys.exit("error: the gdbstub refused the breakpoint")
            reply = rsp.ask("c")
            measured = None
            if reply.startswith(("T", "S")):
                lowest = stack_start
                for addr in range(stack_end, stack_start, CHUNK):
                    n = min(CHUNK, stack_start - addr)
                    data = bytes.fromhex(rsp.ask(f"m{addr:x},{n:x}"))
                    words = [int.from_bytes(data[i : i + 4], "little") for i in range(0, n, 4)]
                    hit = next((i for i, w in enumerate(words) if w != PAINT), None)
                    if hit is not None:
                        lowest = addr + 4 * hit
                        break
                measured = stack_start - lowest
                print(
                    f"stack: {measured} bytes used (high-water mark 0x{lowest:08x}, "
                    f"stack top 0x{stack_start:08x}, {stack_start - stack_end} bytes painted)"
                )
                rsp.ask(f"z0,{stop:x},2")
                rsp.send("c")  # to the semihosting exit; QEMU then quits
            else:
                print(f"error: the firmware ended before `exit_after_loop` ({reply})", file=sys.stderr)
            sock.close()
            code = qemu.wait(timeout=120)
        finally:
            if qemu.poll() is None:
                qemu.kill()
                qemu.wait()
    if measured is None:
        sys.exit(1)
    sys.exit(code)


if __name__ == "__main__":
    main()
