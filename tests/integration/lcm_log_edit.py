#!/usr/bin/env python3
"""Edits an LCM log (lcm-logger's format) the way an attacker or an accident would, for the
dlc replay tests, and says where each edited event sits in the new log, independently of dlc.

    lcm_log_edit.py list LOG
    lcm_log_edit.py flip LOG OUT CHANNEL REP [B]  flip a bit of max|e|'s byte B (0 the first of
                                                  its 8, big-endian; default 7, the last) in
                                                  every report of REP
    lcm_log_edit.py forge LOG OUT CHANNEL REP     insert, before the first report of REP, an
                                                  unsigned copy with max|e| 0
    lcm_log_edit.py duplicate LOG OUT CHANNEL N   insert an exact copy after the Nth event of
                                                  CHANNEL (counting from 0)
    lcm_log_edit.py cut LOG OUT CHANNEL REP       cut the log inside the first event of CHANNEL
                                                  of repetition REP

The events of the new log are numbered 0, 1, ... as lcm-logger numbers them. Each edit prints
one line per edited event, "CHANNEL NUMBER OFFSET", its number and the byte offset of its header
in OUT (cut prints the offset of the cut event's header).

The format (LCM's): per event a big-endian header of sync word 0xEDA1DA01, event number (int64),
timestamp (int64), channel length (int32), data length (int32), then the channel and the data.
A dlc message is LCM's 8-byte fingerprint, then its fields (utime int64, session int64, rep
int32, ...), and its last 92 bytes are its auth_t trailer (key_set first).
"""
import struct
import sys

SYNC = 0xEDA1DA01
HEADER = struct.Struct(">IqqII")
TRAILER = 92
# axis_report_t: fingerprint, utime, session, rep, axis, then max_abs_error.
REP_AT = 8 + 8 + 8
MAX_ABS_ERROR_AT = REP_AT + 4 + 4


def read(path):
    data = open(path, "rb").read()
    events, at = [], 0
    while at + HEADER.size <= len(data):
        sync, number, utime, channel_length, data_length = HEADER.unpack_from(data, at)
        if sync != SYNC:
            raise SystemExit(f"{path}: no event header at byte {at}")
        start = at + HEADER.size
        channel = data[start:start + channel_length].decode()
        payload = data[start + channel_length:start + channel_length + data_length]
        events.append([channel, utime, bytearray(payload)])
        at = start + channel_length + data_length
    return events


def encode(event, number):
    channel, utime, payload = event
    name = channel.encode()
    return HEADER.pack(SYNC, number, utime, len(name), len(payload)) + name + bytes(payload)


def write(path, events):
    """Writes `events` numbered 0, 1, ...; returns each one's byte offset."""
    offsets, at = [], 0
    with open(path, "wb") as out:
        for number, event in enumerate(events):
            offsets.append(at)
            record = encode(event, number)
            out.write(record)
            at += len(record)
    return offsets


def rep_of(event):
    return struct.unpack_from(">i", event[2], REP_AT)[0]


def main():
    command, log = sys.argv[1], sys.argv[2]
    events = read(log)
    if command == "list":
        for number, (channel, utime, payload) in enumerate(events):
            print(channel, number, utime, len(payload))
        return
    out, channel = sys.argv[3], sys.argv[4]
    target = int(sys.argv[5])
    mine = [i for i, e in enumerate(events) if e[0] == channel]
    if command == "flip":
        edited = [i for i in mine if rep_of(events[i]) == target]
        for i in edited:
            events[i][2][MAX_ABS_ERROR_AT + (int(sys.argv[6]) if len(sys.argv) > 6 else 7)] ^= 0x01
    elif command == "forge":
        first = next(i for i in mine if rep_of(events[i]) == target)
        forged = [channel, events[first][1], bytearray(events[first][2])]
        struct.pack_into(">d", forged[2], MAX_ABS_ERROR_AT, 0.0)
        forged[2][-TRAILER:-TRAILER + 8] = bytes(8)  # key_set 0: unsigned
        events.insert(first, forged)
        edited = [first]
    elif command == "duplicate":
        original = mine[target]
        events.insert(original + 1, [channel, events[original][1], bytearray(events[original][2])])
        edited = [original + 1]
    elif command == "cut":
        first = next(i for i in mine if rep_of(events[i]) == target)
        offsets = write(out, events)
        with open(out, "r+b") as f:
            f.truncate(offsets[first] + HEADER.size + len(channel) + len(events[first][2]) // 2)
        print(channel, first, offsets[first])
        return
    else:
        raise SystemExit(f"unknown command {command}")
    if not edited:
        raise SystemExit(f"{log}: no {channel} event of {target}")
    offsets = write(out, events)
    for i in edited:
        print(channel, i, offsets[i])


if __name__ == "__main__":
    main()
