"""The Crazyflie side of CRTP over UDP, for the fake Crazyflie: link control, platform version,
log and param tables of contents (version 2, with a CRC), log blocks (create / append / start /
stop / delete / reset, data with 24-bit millisecond timestamps), param read / write, memory count,
the commander ports (legacy RPYT setpoint, generic commander stop and notify-stop) and the
supervisor (arm, emergency stop). Protocol as cflib 0.1.34 speaks it (see crtp.py). No ROS here.
"""
import errno
import math
import random
import socket
import struct
import threading
import time
import zlib

from . import crtp

LOG_MAX_PAYLOAD = 26  # 30 bytes minus block id and 3 timestamp bytes (cflib LogConfig.MAX_LEN)


class TocEntry(object):
    def __init__(self, ident, group, name, ctype, value=0.0):
        self.ident, self.group, self.name, self.ctype, self.value = ident, group, name, ctype, value

    @property
    def full(self):
        return '%s.%s' % (self.group, self.name)

    def item_bytes(self):
        return bytes([self.ctype]) + self.group.encode() + b'\0' + self.name.encode() + b'\0'


def make_toc(spec):
    """spec: list of (group.name, ctype, value) -> (entries by id, by name, CRC of the table)."""
    entries = [TocEntry(i, n.split('.')[0], n.split('.')[1], t, v) for i, (n, t, v) in enumerate(spec)]
    crc = zlib.crc32(b''.join(e.item_bytes() for e in entries)) & 0xFFFFFFFF
    return entries, {e.full: e for e in entries}, crc


class LogBlock(object):
    def __init__(self, ident):
        self.ident = ident
        self.vars = []   # (TocEntry, fetch type)
        self.period_ms = 0
        self.started = False

    def size(self):
        return sum(crtp.LOG_TYPES[t][1] for _, t in self.vars)


def pack_value(ctype, value):
    code = crtp.LOG_TYPES[ctype][0]
    if code in ('<f', '<e'):
        return struct.pack(code, float(value))
    lo, hi = {'<B': (0, 255), '<H': (0, 65535), '<L': (0, 2 ** 32 - 1), '<b': (-128, 127),
              '<h': (-32768, 32767), '<i': (-2 ** 31, 2 ** 31 - 1)}[code]
    return struct.pack(code, int(min(max(round(value), lo), hi)))


class CrtpServer(object):
    """One client (the first address that talks to it). Callbacks: on_setpoint(kind, values),
    on_param(name, value), on_arm(bool), on_estop()."""

    def __init__(self, bind, log_spec, param_spec, protocol_version=12):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(bind)
        self.sock.settimeout(0.2)
        self.client = None
        self.protocol_version = protocol_version
        self.log_toc, self.log_by_name, self.log_crc = make_toc(log_spec)
        self.param_toc, self.param_by_name, self.param_crc = make_toc(param_spec)
        self.blocks = {}
        self.lock = threading.RLock()
        self.muted = False
        self.counts = {'rx': 0, 'rx_unknown': 0, 'rx_setpoints': 0, 'tx_log': 0, 'tx_junk': 0}
        self.on_setpoint = lambda kind, values: None
        self.on_param = lambda name, value: None
        self.on_arm = lambda arm: None
        self.on_estop = lambda: None
        self._running = True
        self._thread = threading.Thread(target=self._receive, name='crtp_server', daemon=True)
        self._thread.start()

    def close(self):
        self._running = False
        self._thread.join(1.0)
        self.sock.close()

    # -- sending
    def send(self, port, channel, payload):
        if self.client is None or self.muted:
            return
        try:
            self.sock.sendto(bytes([crtp.header(port, channel)]) + bytes(payload), self.client)
        except OSError:
            pass

    def send_raw(self, datagram):
        if self.client is not None and not self.muted:
            try:
                self.sock.sendto(bytes(datagram), self.client)
                self.counts['tx_junk'] += 1
            except OSError:
                pass

    def started_blocks(self):
        with self.lock:
            return [b for b in self.blocks.values() if b.started]

    def send_log(self, block, t_ms):
        """One LOG_DATA packet of a started block with board time t_ms (24 bits kept)."""
        ts = int(t_ms) & 0xFFFFFF
        with self.lock:
            data = b''.join(pack_value(t, e.value) for e, t in block.vars)
        self.send(crtp.PORT_LOGGING, crtp.LOG_DATA,
                  bytes([block.ident, ts & 0xFF, (ts >> 8) & 0xFF, (ts >> 16) & 0xFF]) + data)
        self.counts['tx_log'] += 1

    def junk(self, rng, kind):
        """One malformed datagram of a kind: 'truncated' log data of a started block, log data of an
        'unknown_block', 'oversized' (> 31 bytes), or random bytes on a 'client_port' (a port only
        the client sends on). Each is malformed by construction: a bridge must drop and count it."""
        blocks = self.started_blocks()
        if kind == 'truncated' and blocks:
            b = rng.choice(blocks)
            full = 4 + b.size()
            n = rng.randrange(0, full)  # 0 .. full-1 payload bytes
            payload = bytes([b.ident]) + bytes(rng.randrange(256) for _ in range(full - 1))
            return bytes([crtp.header(crtp.PORT_LOGGING, crtp.LOG_DATA)]) + payload[:n]
        if kind == 'unknown_block':
            ids = {b.ident for b in self.blocks.values()}
            ident = rng.choice([i for i in range(256) if i not in ids])
            n = rng.randrange(0, 30)
            return bytes([crtp.header(crtp.PORT_LOGGING, crtp.LOG_DATA), ident]) + \
                bytes(rng.randrange(256) for _ in range(n))
        if kind == 'oversized':
            n = rng.randrange(32, 80)
            return bytes([crtp.header(rng.choice(crtp.PORTS_FROM_CRAZYFLIE), rng.randrange(4))]) + \
                bytes(rng.randrange(256) for _ in range(n - 1))
        # client_port
        port = rng.choice([p for p in range(16) if p not in crtp.PORTS_FROM_CRAZYFLIE])
        n = rng.randrange(0, 31)
        return bytes([crtp.header(port, rng.randrange(4))]) + bytes(rng.randrange(256) for _ in range(n))

    # -- receiving
    def _receive(self):
        while self._running:
            try:
                data, addr = self.sock.recvfrom(2048)
            except socket.timeout:
                continue
            except OSError:
                break
            if not data:
                continue
            with self.lock:
                if self.client is None or addr != self.client:
                    self.client = addr  # a (re)connecting client
                self.counts['rx'] += 1
            # The callbacks (on_setpoint, ...) run without self.lock: their owner takes its own
            # lock and may call back into this server (lock order owner -> server only).
            try:
                self._handle(data[0], bytes(data[1:]))
            except (IndexError, struct.error, KeyError, ValueError):
                self.counts['rx_unknown'] += 1

    def _handle(self, h, d):
        port, ch = crtp.split_header(h)
        if h == 0xFF:  # null packet: answer with a null packet (the udpdriver's scan probe)
            if not self.muted:
                self.sock.sendto(b'\xff', self.client)
        elif port == crtp.PORT_LINKCTRL and ch == crtp.LINKCTRL_SOURCE:
            self.send(port, ch, b'Bitcraze Crazyflie')
        elif port == crtp.PORT_LINKCTRL and ch == 0:
            self.send(port, ch, d)  # echo
        elif port == crtp.PORT_PLATFORM and ch == crtp.PLATFORM_VERSION and d[0] == crtp.VERSION_GET_PROTOCOL:
            self.send(port, ch, bytes([crtp.VERSION_GET_PROTOCOL, self.protocol_version]))
        elif port == crtp.PORT_MEM and ch == crtp.MEM_INFO and d[0] == crtp.MEM_CMD_INFO_NBR:
            self.send(port, ch, bytes([crtp.MEM_CMD_INFO_NBR, 0]))
        elif port in (crtp.PORT_LOGGING, crtp.PORT_PARAM) and ch == crtp.TOC_CHANNEL:
            self._toc(port, d)
        elif port == crtp.PORT_LOGGING and ch == crtp.LOG_SETTINGS:
            with self.lock:
                self._log_settings(d)
        elif port == crtp.PORT_PARAM and ch == crtp.PARAM_READ:
            e = self.param_toc[struct.unpack('<H', d[:2])[0]]
            self.send(port, ch, d[:2] + b'\0' + pack_param(e))
        elif port == crtp.PORT_PARAM and ch == crtp.PARAM_WRITE:
            e = self.param_toc[struct.unpack('<H', d[:2])[0]]
            with self.lock:
                e.value = struct.unpack(crtp.PARAM_TYPES[e.ctype], d[2:])[0]
            self.on_param(e.full, e.value)
            self.send(port, ch, d[:2] + pack_param(e))
        elif port == crtp.PORT_COMMANDER and ch == 0 and len(d) == 14:
            self.counts['rx_setpoints'] += 1
            self.on_setpoint('rpyt', struct.unpack('<fffH', d))
        elif port == crtp.PORT_COMMANDER_GENERIC and ch == crtp.GENERIC_SETPOINT and d[0] == crtp.TYPE_STOP:
            self.counts['rx_setpoints'] += 1
            self.on_setpoint('stop', ())
        elif port == crtp.PORT_COMMANDER_GENERIC and ch == crtp.GENERIC_META and d[0] == crtp.META_NOTIFY_SETPOINT_STOP:
            self.on_setpoint('notify_stop', struct.unpack('<I', d[1:5]))
        elif port == crtp.PORT_SUPERVISOR and ch == crtp.SUPERVISOR_COMMAND and d[0] == crtp.CMD_ARM_SYSTEM:
            ok = self.on_arm(bool(d[1]))
            self.send(port, ch, bytes([0x80 | crtp.CMD_ARM_SYSTEM, 1 if ok else 0, 1 if (ok and d[1]) else 0]))
        elif (port == crtp.PORT_SUPERVISOR and ch == crtp.SUPERVISOR_COMMAND and d[0] == crtp.CMD_EMERGENCY_STOP) or \
                (port == crtp.PORT_LOCALIZATION and ch == crtp.LOC_GENERIC and d[0] == crtp.LOC_EMERGENCY_STOP):
            self.on_estop()
        else:
            self.counts['rx_unknown'] += 1

    def _toc(self, port, d):
        toc, crc = (self.log_toc, self.log_crc) if port == crtp.PORT_LOGGING else (self.param_toc, self.param_crc)
        if d[0] == crtp.CMD_TOC_INFO_V2:
            extra = bytes([16, 128]) if port == crtp.PORT_LOGGING else b''  # max blocks, max ops
            self.send(port, 0, struct.pack('<BHI', crtp.CMD_TOC_INFO_V2, len(toc), crc) + extra)
        elif d[0] == crtp.CMD_TOC_ITEM_V2:
            i = struct.unpack('<H', d[1:3])[0]
            if i < len(toc):
                self.send(port, 0, bytes([crtp.CMD_TOC_ITEM_V2]) + d[1:3] + toc[i].item_bytes())
        else:
            self.counts['rx_unknown'] += 1

    def _log_settings(self, d):
        cmd = d[0]
        if cmd == crtp.CMD_RESET_LOGGING:
            self.blocks = {}
            self.send(crtp.PORT_LOGGING, 1, bytes([cmd, 0, 0]))
        elif cmd in (crtp.CMD_CREATE_BLOCK_V2, crtp.CMD_APPEND_BLOCK_V2):
            ident = d[1]
            if cmd == crtp.CMD_CREATE_BLOCK_V2 and ident in self.blocks:
                return self.send(crtp.PORT_LOGGING, 1, bytes([cmd, ident, errno.EEXIST]))
            if cmd == crtp.CMD_APPEND_BLOCK_V2 and ident not in self.blocks:
                return self.send(crtp.PORT_LOGGING, 1, bytes([cmd, ident, errno.ENOENT]))
            block = self.blocks.get(ident) or LogBlock(ident)
            new = []
            for k in range(2, len(d) - 2, 3):
                fetch = d[k] & 0x0F
                var = struct.unpack('<H', d[k + 1:k + 3])[0]
                if fetch not in crtp.LOG_TYPES or var >= len(self.log_toc):
                    return self.send(crtp.PORT_LOGGING, 1, bytes([cmd, ident, errno.ENOENT]))
                new.append((self.log_toc[var], fetch))
            if block.size() + sum(crtp.LOG_TYPES[t][1] for _, t in new) > LOG_MAX_PAYLOAD:
                return self.send(crtp.PORT_LOGGING, 1, bytes([cmd, ident, errno.E2BIG]))
            block.vars += new
            self.blocks[ident] = block
            self.send(crtp.PORT_LOGGING, 1, bytes([cmd, ident, 0]))
        elif cmd == crtp.CMD_START_LOGGING:
            b = self.blocks.get(d[1])
            if b is None:
                return self.send(crtp.PORT_LOGGING, 1, bytes([cmd, d[1], errno.ENOENT]))
            b.period_ms, b.started = 10 * d[2], True
            self.send(crtp.PORT_LOGGING, 1, bytes([cmd, d[1], 0]))
        elif cmd in (crtp.CMD_STOP_LOGGING, crtp.CMD_DELETE_BLOCK):
            b = self.blocks.get(d[1])
            if b is not None:
                b.started = False
                if cmd == crtp.CMD_DELETE_BLOCK:
                    del self.blocks[d[1]]
            self.send(crtp.PORT_LOGGING, 1, bytes([cmd, d[1], 0 if b is not None else errno.ENOENT]))
        else:
            self.counts['rx_unknown'] += 1


def pack_param(e):
    code = crtp.PARAM_TYPES[e.ctype]
    return struct.pack(code, float(e.value) if code in ('<f', '<d', '<e') else int(e.value))
