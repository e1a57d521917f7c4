#!/usr/bin/python3
"""A real Modbus peer against the simulated gripper: Debian's python3-pymodbus reads and writes
its registers over Modbus TCP and over Modbus RTU on its pty, and must get the manual's answers
(activation then status 0x3100, gOBJ 2 on an object, gOBJ 3 when opened, fault 0x07, no
exception frames).

Usage: pymodbus_peer_test.py <sim_gripper_peer executable>
Run with Debian's /usr/bin/python3: another python3 first in PATH may lack pymodbus."""

import logging
import subprocess
import sys
import time

from pymodbus.client import ModbusSerialClient, ModbusTcpClient
from pymodbus.pdu import ExceptionResponse

SLAVE = 9
COMMAND = 0x03E8
STATUS = 0x07D0
# The manual's 2F-85 calibration: position 3 at 85 mm, 230 at 0 mm.
OBJECT_WIDTH_M = 0.030
OBJECT_POSITION = round(3 + (0.085 - OBJECT_WIDTH_M) / (0.085 / 227))

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what, flush=True)


class Helper:
    """The simulated gripper in a child process, driven through its stdin."""

    def __init__(self, executable):
        self.process = subprocess.Popen([executable, "--activation-ms", "300"], stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, text=True)
        self.pty = self._field("pty")
        self.port = int(self._field("tcp"))

    def _field(self, name):
        words = self.process.stdout.readline().split()
        if len(words) != 2 or words[0] != name:
            raise RuntimeError(f"helper printed {words!r}, expected '{name} ...'")
        return words[1]

    def command(self, line):
        self.process.stdin.write(line + "\n")
        self.process.stdin.flush()
        answer = self.process.stdout.readline().strip()
        if answer != "ok":
            raise RuntimeError(f"helper answered {answer!r} to {line!r}")

    def close(self):
        self.process.stdin.close()
        return self.process.wait(timeout=10)


class Peer:
    """A pymodbus client that keeps the manual's 200 Hz limit (the device samples its status at
    that rate, so a faster read may still show the state before the last write)."""

    def __init__(self, client):
        self.client = client
        self.last = 0.0
        if not client.connect():
            raise RuntimeError(f"cannot connect {client}")

    def _pace(self):
        wait = self.last + 0.006 - time.monotonic()
        if wait > 0:
            time.sleep(wait)
        self.last = time.monotonic()

    def write(self, words):
        self._pace()
        reply = self.client.write_registers(COMMAND, words, slave=SLAVE)
        check(not reply.isError(), f"FC16 {words} answered {reply}")
        if not reply.isError():
            check(reply.address == COMMAND and reply.count == len(words), f"FC16 echo {reply}")

    def write_single(self, word):
        self._pace()
        reply = self.client.write_register(COMMAND, word, slave=SLAVE)
        check(not reply.isError() and reply.value == word, f"FC06 {word:#06x} answered {reply}")

    def read(self, count, function=4):
        self._pace()
        read = self.client.read_input_registers if function == 4 else self.client.read_holding_registers
        reply = read(STATUS, count, slave=SLAVE)
        if reply.isError():
            raise RuntimeError(f"FC{function:02d} at {STATUS:#06x} answered {reply}")
        return reply.registers

    def read_until(self, done, timeout_s=3.0):
        deadline = time.monotonic() + timeout_s
        while True:
            words = self.read(3)
            if done(words) or time.monotonic() > deadline:
                return words
            time.sleep(0.02)


def hexwords(words):
    return " ".join(f"{w:04X}" for w in words)


def session(name, peer, helper):
    print(f"-- {name}", flush=True)
    peer.write([0x0000, 0x0000, 0x0000])
    check(peer.read(1) == [0x0000], f"{name}: status after reset is 0x0000")

    peer.write([0x0100, 0x0000, 0x0000])
    check(peer.read(1) == [0x1100], f"{name}: activating shows 0x1100 (gACT 1, gSTA 1)")
    words = peer.read_until(lambda w: w[0] == 0x3100)
    check(words[0] == 0x3100, f"{name}: activated shows 0x3100, got {hexwords(words)}")
    check(peer.read(1, function=3) == [0x3100], f"{name}: FC03 reads the same status")

    helper.command(f"object {OBJECT_WIDTH_M}")
    peer.write([0x0900, 0x00FF, 0xFFFF])
    words = peer.read_until(lambda w: (w[0] >> 14) != 0)
    check(words[0] == 0xB900 and words[1] == 0x00FF, f"{name}: closed on the object: gOBJ 2, echo FF, got "
          f"{hexwords(words)}")
    check(abs((words[2] >> 8) - OBJECT_POSITION) <= 1, f"{name}: stopped at position {OBJECT_POSITION}, got "
          f"{words[2] >> 8}")

    peer.write([0x0900, 0x0000, 0xFFFF])
    words = peer.read_until(lambda w: (w[0] >> 14) != 0 and (w[1] & 0xFF) == 0)
    check(words == [0xF900, 0x0000, 0x0300], f"{name}: opened: gOBJ 3 at position 3, got {hexwords(words)}")

    peer.write_single(0x0000)
    check(peer.read(1) == [0x0000], f"{name}: FC06 reset gives 0x0000")

    # The status is sampled at 200 Hz, later still on a loaded machine: each change is waited for.
    peer.write([0x0800, 0x00FF, 0xFFFF])
    words = peer.read_until(lambda w: w[1] >> 8 == 0x07)
    check(words[1] >> 8 == 0x07, f"{name}: rGTO without rACT is fault 0x07, got {hexwords(words)}")

    helper.command("fault 0x0E")
    words = peer.read_until(lambda w: (w[1] >> 8) & 0x0F == 0x0E)
    check((words[1] >> 8) & 0x0F == 0x0E, f"{name}: injected over-current shows gFLT 0x0E, got {hexwords(words)}")
    helper.command("clear")
    peer.write([0x0000, 0x0000, 0x0000])
    check(peer.read_until(lambda w: w[1] >> 8 == 0x00)[1] >> 8 == 0x00, f"{name}: a reset clears the latched fault")

    peer._pace()
    reply = peer.client.read_coils(0, 8, slave=SLAVE)
    check(reply.isError() and not isinstance(reply, ExceptionResponse),
          f"{name}: read coils gets no answer at all (no exception frame), got {reply}")
    check(peer.read(1) == [0x0000], f"{name}: the device answers again afterwards")


def main():
    logging.basicConfig(level=logging.CRITICAL)
    helper = Helper(sys.argv[1])
    # pymodbus 3.0 truncates timeouts to whole seconds (0.5 would make its sockets non-blocking).
    try:
        tcp = Peer(ModbusTcpClient("127.0.0.1", port=helper.port, timeout=1, retries=0))
        try:
            session("Modbus TCP", tcp, helper)
        finally:
            tcp.client.close()
        rtu = Peer(ModbusSerialClient(helper.pty, baudrate=115200, bytesize=8, parity="N", stopbits=1,
                                      timeout=1, retries=0))
        try:
            session("Modbus RTU on " + helper.pty, rtu, helper)
        finally:
            rtu.client.close()
    finally:
        check(helper.close() == 0, "the simulator exits cleanly")
    print("failures:", len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
