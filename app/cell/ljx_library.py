"""The declarations of Keyence's LJX8_IF library for ctypes, and its loader.

WRITTEN FROM MEMORY, TO BE CHECKED AGAINST THE USER'S LJX8_IF.h / LJX8_ErrorCode.h AND THE
COMMUNICATION LIBRARY REFERENCE BEFORE FIRST USE ON A REAL CONTROLLER:

- the struct layouts below (natural alignment, LONG = 32 bit) and the function signatures;
  ``WINAPI`` is assumed to be the platform C convention (true on Linux and 64-bit Windows;
  32-bit Windows would need ``ctypes.WinDLL``);
- the return codes in :data:`RETURN_CODES`, the batch position modes (0x00 current batch,
  0x02 the batch named in the request), the high-speed send position 0x02 (next profile) and
  the callback's notification bits (0x1 interrupted, 0x10000 batch end);
- the setting addresses in :data:`SETTINGS` (type 0x10 + program number; category, item) and
  their encodings (sampling cycle as an index into :data:`SAMPLING_HZ`; Z range as an index
  into the head's ranges, full range first; Z centre as int32 in 0.01 µm of device Z),
  written to the running settings area (depth 0x01) so nothing wears the flash.
"""

from __future__ import annotations

import ctypes
import socket
import threading
from pathlib import Path

from app.cell.devices import DeviceFault

BYTE, WORD, DWORD, LONG = ctypes.c_uint8, ctypes.c_uint16, ctypes.c_uint32, ctypes.c_int32


class EthernetConfig(ctypes.Structure):
    """LJX8IF_ETHERNET_CONFIG."""

    _fields_ = [("abyIpAddress", BYTE * 4), ("wPortNo", WORD), ("reserve", BYTE * 2)]


class TargetSetting(ctypes.Structure):
    """LJX8IF_TARGET_SETTING (passed by value)."""

    _fields_ = [("byType", BYTE), ("byCategory", BYTE), ("byItem", BYTE), ("reserve", BYTE),
                ("byTarget1", BYTE), ("byTarget2", BYTE), ("byTarget3", BYTE),
                ("byTarget4", BYTE)]


class ProfileInfo(ctypes.Structure):
    """LJX8IF_PROFILE_INFO."""

    _fields_ = [("byProfileCount", BYTE), ("reserve1", BYTE), ("byLuminanceOutput", BYTE),
                ("reserve2", BYTE), ("wProfileDataCount", WORD), ("reserve3", BYTE * 2),
                ("lXStart", LONG), ("lXPitch", LONG)]


class BatchRequest(ctypes.Structure):
    """LJX8IF_GET_BATCH_PROFILE_REQUEST."""

    _fields_ = [("byTargetBank", BYTE), ("byPositionMode", BYTE), ("reserve", BYTE * 2),
                ("dwGetBatchNo", DWORD), ("dwGetProfileNo", DWORD),
                ("byGetProfileCount", BYTE), ("byErase", BYTE), ("reserve2", BYTE * 2)]


class BatchResponse(ctypes.Structure):
    """LJX8IF_GET_BATCH_PROFILE_RESPONSE (the 32-byte block of the batch-dump format)."""

    _fields_ = [("dwCurrentBatchNo", DWORD), ("dwCurrentBatchProfileCount", DWORD),
                ("dwOldestBatchNo", DWORD), ("dwOldestBatchProfileCount", DWORD),
                ("dwGetBatchNo", DWORD), ("dwGetBatchProfileCount", DWORD),
                ("dwGetBatchTopProfileNo", DWORD), ("byGetProfileCount", BYTE),
                ("byCurrentBatchCommited", BYTE), ("reserve", BYTE * 2)]


class PreStartRequest(ctypes.Structure):
    """LJX8IF_HIGH_SPEED_PRE_START_REQ."""

    _fields_ = [("bySendPosition", BYTE), ("reserve", BYTE * 3)]


class VersionInfo(ctypes.Structure):
    """LJX8IF_VERSION_INFO (returned by value)."""

    _fields_ = [("nMajorNumber", ctypes.c_int), ("nMinorNumber", ctypes.c_int),
                ("nRevisionNumber", ctypes.c_int), ("nBuildNumber", ctypes.c_int)]


# void (*LJX8IF_CALLBACK)(BYTE* pBuffer, DWORD dwSize, DWORD dwCount, DWORD dwNotify,
#                         DWORD dwUser): dwCount profiles of dwSize bytes each
Callback = ctypes.CFUNCTYPE(None, ctypes.POINTER(BYTE), DWORD, DWORD, DWORD, DWORD)

_P = ctypes.POINTER
_SIGNATURES: dict[str, tuple[list[object], object]] = {
    "Initialize": ([], LONG),
    "Finalize": ([], LONG),
    "GetVersion": ([], VersionInfo),
    "EthernetOpen": ([LONG, _P(EthernetConfig)], LONG),
    "CommunicationClose": ([LONG], LONG),
    "GetError": ([LONG, BYTE, _P(BYTE), _P(WORD)], LONG),
    "ClearMemory": ([LONG], LONG),
    "SetSetting": ([LONG, BYTE, TargetSetting, ctypes.c_void_p, DWORD, _P(DWORD)], LONG),
    "GetSetting": ([LONG, BYTE, TargetSetting, ctypes.c_void_p, DWORD], LONG),
    "StartMeasure": ([LONG], LONG),
    "StopMeasure": ([LONG], LONG),
    "GetBatchProfile": ([LONG, _P(BatchRequest), _P(BatchResponse), _P(ProfileInfo),
                         _P(DWORD), DWORD], LONG),
    "InitializeHighSpeedDataCommunication": ([LONG, _P(EthernetConfig), WORD, Callback, DWORD,
                                              DWORD], LONG),
    "PreStartHighSpeedDataCommunication": ([LONG, _P(PreStartRequest), _P(ProfileInfo)], LONG),
    "StartHighSpeedDataCommunication": ([LONG], LONG),
    "StopHighSpeedDataCommunication": ([LONG], LONG),
    "FinalizeHighSpeedDataCommunication": ([LONG], LONG),
}

RETURN_CODES: dict[int, str] = {
    0x1000: "failed to open the communication path",
    0x1001: "the communication path is not open",
    0x1002: "send failed",
    0x1003: "receive failed",
    0x1004: "timeout",
    0x1005: "out of memory",
    0x1006: "parameter error",
    0x1007: "malformed response",
    0x1009: "high-speed communication: no device",
    0x100A: "high-speed communication already open",
    0x100B: "high-speed communication already receiving",
    0x100C: "buffer too short",
}
# the link itself failed: asking the controller for its errors would only time out again
LINK_CODES = frozenset({0x1000, 0x1001, 0x1002, 0x1003, 0x1004})

DEPTH_RUNNING = 0x01
SAMPLING_HZ: tuple[float, ...] = (10, 20, 50, 100, 200, 500, 1000, 2000, 4000, 8000, 16000)
SETTINGS: dict[str, tuple[int, int]] = {    # name -> (category, item) in a program's settings
    "sampling_cycle": (0x00, 0x02),
    "batch_measurement": (0x00, 0x03),
    "batch_points": (0x00, 0x0A),
    "z_range": (0x02, 0x06),
    "z_center": (0x02, 0x07),
}
BATCH_POS_CURRENT, BATCH_POS_SPEC = 0x00, 0x02
SEND_POSITION_NEXT = 0x02
NOTIFY_BATCH_END = 0x10000
MAX_POINTS = 3200
PROFILE_OVERHEAD = 24 + 4            # header + footer bytes around the data words
POLL_S = 0.01


def meaning(rc: int) -> str:
    """What an LJX8IF return code means."""
    return RETURN_CODES.get(rc, "the controller refused the command")


class LjxLibrary:
    """The vendor library at one path, loaded once per process, initialized while in use."""

    _loaded: dict[Path, LjxLibrary] = {}
    _registry_lock = threading.Lock()

    def __init__(self, path: Path) -> None:
        self.path = path
        self.dll = ctypes.CDLL(str(path))
        for short, (argtypes, restype) in _SIGNATURES.items():
            function = getattr(self.dll, f"LJX8IF_{short}")
            function.argtypes, function.restype = argtypes, restype
        self._users = 0
        self._lock = threading.Lock()

    @classmethod
    def shared(cls, path: Path) -> LjxLibrary:
        """The process's instance for `path`; OSError if it cannot be loaded, AttributeError
        if it lacks a function."""
        key = path.resolve()
        with cls._registry_lock:
            if key not in cls._loaded:
                if not key.is_file():
                    raise FileNotFoundError(f"{path}: no such file")
                cls._loaded[key] = cls(key)
            return cls._loaded[key]

    def call(self, short: str, *args: object) -> int:
        """Call LJX8IF_<short>; its return code."""
        return int(getattr(self.dll, f"LJX8IF_{short}")(*args))

    def version(self) -> str:
        """The library's version, major.minor.revision.build."""
        v = self.dll.LJX8IF_GetVersion()
        return f"{v.nMajorNumber}.{v.nMinorNumber}.{v.nRevisionNumber}.{v.nBuildNumber}"

    def acquire(self, device: str) -> None:
        """Register a user; the first one initializes the library."""
        with self._lock:
            if self._users == 0:
                rc = self.call("Initialize")
                if rc:
                    raise DeviceFault(device, f"LJX8IF_Initialize failed: {meaning(rc)}", rc)
            self._users += 1

    def release(self) -> None:
        """Drop a user; the last one finalizes the library."""
        with self._lock:
            if self._users == 0:
                return
            self._users -= 1
            if self._users == 0:
                self.call("Finalize")


def ethernet_config(host: str, port: int) -> EthernetConfig:
    """The open parameters for host:port; OSError if the host does not resolve to IPv4."""
    address = socket.getaddrinfo(host, port, socket.AF_INET, socket.SOCK_STREAM)[0][4][0]
    cfg = EthernetConfig()
    cfg.abyIpAddress[:] = list(socket.inet_aton(str(address)))
    cfg.wPortNo = port
    return cfg


