#!/usr/bin/env python3
"""Writes the hand-made seeds of the fuzz targets whose input is a program rather than a
file format (corpus/robot_interface). The byte layout follows legd::fuzz::Bytes
(fuzz_support.hpp) and the operations of fuzz_robot_interface.cpp. Run from tests/fuzz:
    ./make_seeds.py
"""
import struct

def u8(v): return bytes([v & 0xFF])
def u16(v): return struct.pack('<H', v & 0xFFFF)
def number(value, rng):
    """A value in [-rng, rng] as Bytes::number() reads it: a kind byte >= 32, then u16."""
    raw = round((value / rng + 1.0) * 32767.5)
    return u8(0x80) + u16(max(0, min(0xFFFF, raw)))

JOINTS = 12
# joint order LF, RF, LH, RH x HAA, HFE, KFE
STAND = [0.0, 0.4, -0.8, 0.0, 0.4, -0.8, 0.0, -0.4, 0.8, 0.0, -0.4, 0.8]

def begin_tick(): return u8(0)
def collect(): return u8(5)
def drive_reply(j, q, how=0, extra=b''):
    # op 2, joint, how, [counter], mode 4, status 0, q, dq, tau, temperature 35, [...]
    out = u8(2) + u8(j) + u8(how)
    if how & 1: out += extra[:1]; extra = extra[1:]
    out += u8(4) + u16(0) + number(q, 20.0) + number(0.0, 50.0) + number(5.0, 100.0) + u8(35)
    return out + extra
def imu_reply():
    out = u8(4) + u8(0) + u8(0)
    for q in (1.0, 0.0, 0.0, 0.0): out += number(q, 1.0)
    for _ in range(3): out += number(0.01, 40.0)
    for a in (0.0, 0.0, 9.81): out += number(a, 160.0)
    return out
def send(mode=4, torque=3.0):
    out = u8(7) + u8(1)  # the full count
    for j in range(JOINTS):
        out += u8(mode) + number(torque, 45.0) + number(STAND[j], 10.0) + number(0.0, 30.0)
        out += number(80.0, 1400.0) + number(2.0, 140.0)
    return out

def good_tick():
    return begin_tick() + b''.join(drive_reply(j, STAND[j]) for j in range(JOINTS)) + imu_reply() + collect() + send()

with open('corpus/robot_interface/three_good_ticks', 'wb') as f:
    f.write(good_tick() * 3)

# Faults: a stale counter (how 1), a corrupted byte (how 4), a reply on the wrong bus
# (how 8), a foreign classic frame, a torque over the limit (refused set), a silent tick.
faulty = good_tick()
faulty += begin_tick()
faulty += drive_reply(0, 0.1, how=1, extra=u8(0x33))
faulty += drive_reply(1, 0.2, how=4, extra=u8(5) + u8(3))
faulty += drive_reply(2, 0.3, how=8, extra=u8(3))
faulty += u8(1) + u8(1) + u16(0x123) + u8(8) + bytes(range(8)) + u8(0)   # classic frame on can0
faulty += collect() + send(torque=44.0)
faulty += begin_tick() + collect() + begin_tick() + collect() + send(mode=2)
with open('corpus/robot_interface/faults', 'wb') as f:
    f.write(faulty)
