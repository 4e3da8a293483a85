"""The 32-bit keys DRFID-SLAM gives tags and agents' starts (rescue_slam::drfidKey), so that tests can match the
placeholders ("*XXXXXXXX") in published graphs with full UIDs."""


def fnv1a(data):
    h = 2166136261
    for b in data:
        h = ((h ^ b) * 16777619) & 0xFFFFFFFF
    return h


def key(uid):
    if uid.startswith("*"):
        return int(uid[1:], 16)
    if uid.startswith("start/"):
        return fnv1a(uid.encode()) | 0x80000000
    return fnv1a(bytes.fromhex(uid)) & 0x7FFFFFFF
