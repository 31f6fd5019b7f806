#!/usr/bin/python3
"""Validates molar run records (JSON Lines or single JSON files) against experiments/records.schema.json.

usage: validate_records.py RECORDS... [--schema FILE]
Prints one line per invalid record (file:line: message at path) and a summary; exit code 0 when every
record is valid, 1 otherwise, 2 when a file is not JSON. Needs Debian's python3-jsonschema.
"""
import json
import pathlib
import sys

import jsonschema


def main(argv):
    schema_file = pathlib.Path(__file__).with_name("records.schema.json")
    files = []
    args = iter(argv)
    for a in args:
        if a == "--schema":
            schema_file = pathlib.Path(next(args))
        else:
            files.append(a)
    validator = jsonschema.Draft202012Validator(json.loads(schema_file.read_text()))
    count = bad = 0
    for f in files:
        text = pathlib.Path(f).read_text()
        lines = text.splitlines() if f.endswith(".jsonl") else [text]
        for number, line in enumerate(lines, 1):
            if not line.strip():
                continue
            try:
                record = json.loads(line)
            except json.JSONDecodeError as e:
                print(f"{f}:{number}: not JSON: {e}")
                return 2
            count += 1
            errors = sorted(validator.iter_errors(record), key=lambda e: list(e.path))
            if errors:
                bad += 1
                print(f"{f}:{number}: {errors[0].message} at {'/'.join(map(str, errors[0].path))}")
    print(f"{count} records, {bad} invalid")
    return 1 if bad or count == 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
