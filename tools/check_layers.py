#!/usr/bin/env python3
"""Fails when a file of src/ or include/radiant includes a header of a higher
floor (or of another folder on its own floor), or reaches Embree outside
src/accel/ or OpenImageIO outside src/oiio/ (the module radiant loads only
when it needs a format other than EXR). The floors are written down once,
in tools/layers.txt. Usage: check_layers.py [ROOT] (default: the checkout)."""
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


def read_floors(path):
    """Maps each folder or header (relative to the root) to (floor index, unit)."""
    owner = {}
    floor = 0
    for line in path.read_text().splitlines():
        words = line.split('#', 1)[0].split()
        if not words:
            continue
        for item in words[1:]:
            owner[item] = (floor, item if item.startswith('src/') else 'include/radiant')
        floor += 1
    return owner


def place(relpath, owner):
    """The (floor, unit) of a file of the tree, or None when it is on no floor."""
    if relpath in owner:
        return owner[relpath]
    folder = str(pathlib.PurePosixPath(relpath).parent)
    return owner.get(folder)


def target_of(name, root):
    """The file of the tree an include line names, or None (a system header)."""
    for candidate in ('include/' + name, 'src/' + name):
        if (root / candidate).is_file():
            return candidate
    return None


def outside_owner(root, files, owner, pattern, problem, also=None):
    """The lines of files outside the folder `owner` that match `pattern`
    (or, for files in src/, the `also` pattern): "<file>:<line>: <problem>"."""
    problems = []
    for path in files:
        rel = path.relative_to(root).as_posix()
        if rel.startswith(owner):
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            if re.match(pattern, line):
                problems.append(f'{rel}:{number}: {problem}')
            elif also and rel.startswith('src/') and re.search(also[0], line.split('//', 1)[0]):
                problems.append(f'{rel}:{number}: {also[1]}')
    return problems


def embree_outside_accel(root, files):
    """Only src/accel/ reaches Embree: no embree3/ include elsewhere, and no
    call of Scene::accel() in src/ (it is there for the tests of src/accel/)."""
    return outside_owner(root, files, 'src/accel/', r'\s*#\s*include\s*[<"]embree', 'includes Embree outside src/accel/',
                         (r'\baccel\(\)', 'calls Scene::accel() outside src/accel/'))


def oiio_outside_module(root, files):
    """Only src/oiio/ (the module radiant_oiio) includes OpenImageIO."""
    return outside_owner(root, files, 'src/oiio/', r'\s*#\s*include\s*[<"]OpenImageIO/',
                         'includes OpenImageIO outside src/oiio/')


def check(root):
    owner = read_floors(root / 'tools' / 'layers.txt')
    problems, unplaced = [], []
    files = sorted(p for d in ('src', 'include/radiant') for p in (root / d).rglob('*')
                   if p.suffix in ('.h', '.cpp'))
    for path in files:
        rel = path.relative_to(root).as_posix()
        here = place(rel, owner)
        if here is None:
            unplaced.append(rel)
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            match = INCLUDE.match(line)
            target = target_of(match.group(1), root) if match else None
            there = place(target, owner) if target else None
            if there is None:
                continue
            upward = there[0] > here[0]
            sideways = there[0] == here[0] and there[1] != here[1] and 'include/radiant' not in (here[1], there[1])
            if upward or sideways:
                problems.append(f'{rel}:{number}: includes {match.group(1)} '
                                f'({"a higher floor" if upward else "another folder of its floor"})')
            elif there is None and target:
                unplaced.append(target)
    problems += embree_outside_accel(root, files)
    problems += oiio_outside_module(root, files)
    for rel in sorted(set(unplaced)):
        problems.append(f'{rel}: on no floor of tools/layers.txt')
    return problems


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    problems = check(root)
    for p in problems:
        print(p)
    print(f'{len(problems)} layering violation(s)')
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
