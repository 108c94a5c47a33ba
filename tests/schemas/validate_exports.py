#!/usr/bin/env python3
"""Every JSON file digihead-cli exports validates against its format's schema.

usage: validate_exports.py DIGIHEAD_CLI SCHEMA_DIR WORK_DIR

Makes a small synthetic drive (its truth masks copied in as hand masks),
auto-annotates it with confidence, exports COCO (hand, auto, both) and
labelme, and validates each JSON file with jsonschema (Draft 7). Exits 1
naming the first file and the failure.
"""
import json
import pathlib
import shutil
import subprocess
import sys

import jsonschema


def run(*args):
    r = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed ({r.returncode}): {' '.join(map(str, args))}\n{r.stdout}{r.stderr}")


def main():
    cli, schemas, work = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    drive = work / "drive"
    run(cli, "synth", "--style", "city", "--frames", "24", "--size", "96x64", "--quiet", "--out", drive)
    # A short synthetic drive has (almost) no simulated hand masks: its exact ones stand in.
    shutil.copytree(drive / "truth" / "regions", drive / "annotations" / "regions", dirs_exist_ok=True)
    run(cli, "annotate", drive, "--train", drive, "--classes", "truth", "--train-classes", "truth", "--cell", "4",
        "--confidence", "--quiet", "--out", work / "auto")
    exports = {
        "coco-hand": ["--format", "coco"],
        "coco-auto": ["--format", "coco", "--source", "auto", "--auto", work / "auto"],
        "coco-both": ["--format", "coco", "--source", "both", "--auto", work / "auto"],
        "labelme": ["--format", "labelme"],
    }
    for name, args in exports.items():
        run(cli, "export", drive, *args, "--quiet", "--out", work / name)
    checks = [
        ("coco_instances.schema.json", sorted(work.glob("coco-*/**/instances.json"))),
        ("labelme.schema.json", sorted((work / "labelme").glob("*.json"))),
    ]
    count = 0
    for schema_name, files in checks:
        schema = json.loads((schemas / schema_name).read_text())
        jsonschema.Draft7Validator.check_schema(schema)
        validator = jsonschema.Draft7Validator(schema)
        if not files:
            sys.exit(f"no files to check against {schema_name}")
        for f in files:
            errors = sorted(validator.iter_errors(json.loads(f.read_text())), key=lambda e: list(e.path))
            if errors:
                e = errors[0]
                sys.exit(f"{f}: {'/'.join(map(str, e.path))}: {e.message} ({len(errors)} errors; schema {schema_name})")
            count += 1
    scored = json.loads((work / "coco-auto" / "instances.json").read_text())["annotations"]
    if not scored or any("score" not in a for a in scored):
        sys.exit("coco-auto: every auto annotation must carry a score")
    print(f"{count} exported JSON files match their schemas")


if __name__ == "__main__":
    main()
