#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Validates a JSON document against one schema of a folder of shbake schemas the way a
user would, with Python's jsonschema (draft-07): every *.schema.json of the folder is known
by its "$id" (https://shbake.dev/formats/FILE), so a schema's relative
"common.schema.json#/definitions/NAME" resolves to the sibling file, with no network.

usage: validate_with_jsonschema.py FORMATS_DIR SCHEMA_FILE DOCUMENT
Exit 0 when the document is valid; 1 with one line per violation ("pointer: message").
"""
import json
import pathlib
import sys

import jsonschema


def validator_for(folder, schema_file):
    schemas = [json.loads(p.read_text()) for p in sorted(folder.glob("*.schema.json"))]
    schema = json.loads((folder / schema_file).read_text())
    try:
        from referencing import Registry, Resource
    except ImportError:  # jsonschema before 4.18 (Debian 12's): a resolver with a store
        store = {s["$id"]: s for s in schemas}
        return jsonschema.Draft7Validator(schema, resolver=jsonschema.RefResolver.from_schema(schema, store=store))
    registry = Registry().with_resources((s["$id"], Resource.from_contents(s)) for s in schemas)
    return jsonschema.Draft7Validator(schema, registry=registry)


def main(argv):
    if len(argv) != 4:
        sys.exit(__doc__)
    validator = validator_for(pathlib.Path(argv[1]), argv[2])
    document = json.loads(pathlib.Path(argv[3]).read_text())
    errors = sorted(validator.iter_errors(document), key=lambda e: list(map(str, e.absolute_path)))
    for e in errors:
        print("/" + "/".join(map(str, e.absolute_path)) + ": " + e.message)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
