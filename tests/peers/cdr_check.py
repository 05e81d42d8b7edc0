"""CDR by rosbags for the values the Rust side serialized.

stdin:  {"msg_dir": "<path of msg/>",
         "samples": [{"type": "pkg/msg/Name", "value": {...serde_json of the struct...},
                      "cdr_hex": "<our bytes>"}, ...]}
stdout: {"results": [{"type": ..., "rosbags_hex": ..., "decoded_equal": true, "decoded": {...},
                      "error": null}, ...]}

The value is rebuilt as a rosbags message by walking rosbags' field definitions (so every
field name must match the .msg), serialized little-endian with serialize_cdr; our bytes are
decoded with deserialize_cdr and compared here with the value (Python parses JSON floats
exactly; serde_json without its float_roundtrip feature does not).
"""

import traceback

import numpy as np
from rosbags.interfaces import Nodetype

from _common import read_request, reply, typestore_with_ours

DTYPES = {
    'bool': np.bool_, 'byte': np.uint8, 'char': np.uint8,
    'int8': np.int8, 'uint8': np.uint8, 'int16': np.int16, 'uint16': np.uint16,
    'int32': np.int32, 'uint32': np.uint32, 'int64': np.int64, 'uint64': np.uint64,
    'float32': np.float32, 'float64': np.float64,
}


def build(store, typename, value):
    """A rosbags message of `typename` from a JSON object with exactly its fields."""
    _, fields = store.fielddefs[typename]
    names = [name for name, _ in fields]
    if sorted(names) != sorted(value):
        raise ValueError(f'{typename}: fields {names} but the value has {list(value)}')
    kwargs = {name: build_field(store, desc, value[name]) for name, desc in fields}
    return store.types[typename](**kwargs)


def build_field(store, desc, value):
    kind, rest = desc
    if kind == Nodetype.BASE:
        return value
    if kind == Nodetype.NAME:
        return build(store, rest, value)
    (sub_kind, sub_rest), _count = rest
    if sub_kind == Nodetype.BASE and sub_rest[0] in DTYPES:
        return np.array(value, dtype=DTYPES[sub_rest[0]])
    return [build_field(store, (sub_kind, sub_rest), v) for v in value]


def plain(store, obj):
    """A decoded message as JSON-able data (its fields only, no constants)."""
    if hasattr(obj, '__msgtype__'):
        _, fields = store.fielddefs[obj.__msgtype__]
        return {name: plain(store, getattr(obj, name)) for name, _ in fields}
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, list):
        return [plain(store, x) for x in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def main():
    req = read_request()
    store = typestore_with_ours(req['msg_dir'])
    results = []
    for sample in req['samples']:
        typename = sample['type']
        out = {'type': typename, 'rosbags_hex': None, 'decoded_equal': False, 'decoded': None,
               'error': None}
        try:
            msg = build(store, typename, sample['value'])
            out['rosbags_hex'] = bytes(store.serialize_cdr(msg, typename, little_endian=True)).hex()
            decoded = store.deserialize_cdr(bytes.fromhex(sample['cdr_hex']), typename)
            out['decoded'] = plain(store, decoded)
            out['decoded_equal'] = out['decoded'] == sample['value']
        except Exception:  # reported to the Rust test, which fails with it
            out['error'] = traceback.format_exc()
        results.append(out)
    reply({'results': results})


if __name__ == '__main__':
    main()
