"""CRTP constants and framing shared by the bridge's packet check and the fake Crazyflie.

Framing over UDP (cflib/crtp/udpdriver.py, cflib 0.1.34; the firmware's SITL build): one CRTP
packet per datagram, byte 0 the header ((port & 0xF) << 4 | 0b11 << 2 | channel & 0x3), then 0..30
payload bytes, no checksum. Ports and commands as cflib names them (crtpstack.py, log.py, param.py,
toc.py, commander.py, supervisor.py, mem/__init__.py, platformservice.py).
"""
MAX_DATA = 30

PORT_CONSOLE, PORT_PARAM, PORT_COMMANDER, PORT_MEM, PORT_LOGGING = 0x0, 0x2, 0x3, 0x4, 0x5
PORT_LOCALIZATION, PORT_COMMANDER_GENERIC, PORT_SETPOINT_HL, PORT_SUPERVISOR = 0x6, 0x7, 0x8, 0x9
PORT_PLATFORM, PORT_LINKCTRL = 0xD, 0xF
# Ports a Crazyflie sends on towards the client (the rest are client -> Crazyflie only).
PORTS_FROM_CRAZYFLIE = (PORT_CONSOLE, PORT_PARAM, PORT_MEM, PORT_LOGGING, PORT_LOCALIZATION,
                        PORT_SUPERVISOR, PORT_PLATFORM, PORT_LINKCTRL)

# TOC (log and param, channel 0), version 2 (protocol version >= 4): up to 16k entries.
TOC_CHANNEL = 0
CMD_TOC_ITEM_V2, CMD_TOC_INFO_V2 = 2, 3
# Log settings (channel 1) and data (channel 2).
LOG_SETTINGS, LOG_DATA = 1, 2
CMD_CREATE_BLOCK, CMD_APPEND_BLOCK, CMD_DELETE_BLOCK = 0, 1, 2
CMD_START_LOGGING, CMD_STOP_LOGGING, CMD_RESET_LOGGING = 3, 4, 5
CMD_CREATE_BLOCK_V2, CMD_APPEND_BLOCK_V2 = 6, 7
# Log variable types (cflib LogTocElement.types): id -> (struct code, size).
LOG_TYPES = {1: ('<B', 1), 2: ('<H', 2), 3: ('<L', 4), 4: ('<b', 1), 5: ('<h', 2), 6: ('<i', 4),
             7: ('<f', 4), 8: ('<e', 2)}
LOG_FLOAT, LOG_UINT16 = 7, 2
# Param channels and types (cflib ParamTocElement.types).
PARAM_READ, PARAM_WRITE, PARAM_MISC = 1, 2, 3
PARAM_TYPES = {0x08: '<B', 0x09: '<H', 0x0A: '<L', 0x0B: '<Q', 0x00: '<b', 0x01: '<h', 0x02: '<i',
               0x03: '<q', 0x05: '<e', 0x06: '<f', 0x07: '<d'}
PARAM_UINT8, PARAM_UINT16, PARAM_FLOAT = 0x08, 0x09, 0x06
# Generic commander (port 7): channel 0 setpoints (type byte first), channel 1 meta commands.
GENERIC_SETPOINT, GENERIC_META = 0, 1
TYPE_STOP = 0
META_NOTIFY_SETPOINT_STOP = 0
# Supervisor (port 9, CRTP protocol >= 12): channel 1 commands; answers have bit 7 set.
SUPERVISOR_COMMAND = 1
CMD_ARM_SYSTEM, CMD_EMERGENCY_STOP, CMD_EMERGENCY_STOP_WATCHDOG = 0x01, 0x03, 0x04
# Localization generic channel (legacy emergency stop).
LOC_GENERIC, LOC_EMERGENCY_STOP = 1, 3
# Platform (port 13): channel 1 version commands. Link control (port 15): channel 1 "source".
PLATFORM_VERSION, VERSION_GET_PROTOCOL = 1, 0
LINKCTRL_SOURCE = 1
MEM_INFO, MEM_CMD_INFO_NBR = 0, 1


def header(port, channel):
    return ((port & 0x0F) << 4) | (0x3 << 2) | (channel & 0x03)


def split_header(h):
    return (h >> 4) & 0x0F, h & 0x03
