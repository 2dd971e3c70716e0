#!/usr/bin/env python3
"""Validate JSON or TOML files against a JSON Schema (draft 2020-12).

Usage: validate_json.py SCHEMA FILE [FILE ...]
FILE ending in .toml is read with tomllib. Prints one line per violation
(file, location in the document, message) and exits 1 if there is any,
2 on a usage or read error.
"""
import json
import sys
import tomllib

import jsonschema


def load(path):
    if path.endswith(".toml"):
        with open(path, "rb") as stream:
            return tomllib.load(stream)
    with open(path, encoding="utf-8") as stream:
        return json.load(stream)


def main(arguments):
    if len(arguments) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    with open(arguments[0], encoding="utf-8") as stream:
        schema = json.load(stream)
    validator_class = jsonschema.validators.validator_for(schema)
    validator_class.check_schema(schema)
    validator = validator_class(schema)
    failures = 0
    for path in arguments[1:]:
        try:
            document = load(path)
        except (OSError, ValueError) as error:
            print(f"{path}: cannot read: {error}")
            return 2
        for error in sorted(validator.iter_errors(document), key=lambda e: list(e.path)):
            where = "/".join(str(part) for part in error.absolute_path) or "(document)"
            print(f"{path}: {where}: {error.message}")
            failures += 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
