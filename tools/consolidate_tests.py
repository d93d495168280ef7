"""Move tests/*.rs into one integration-test binary tests/integration/ (ripgrep's layout).
Run from the repository root. Idempotent for files already moved."""
import os, re, subprocess, sys
root = os.getcwd()
files = sorted(f for f in os.listdir('tests') if f.endswith('.rs'))
os.makedirs('tests/integration', exist_ok=True)
mods = []
for f in files:
    name = f[:-3]
    src = f'tests/{f}'
    dst = f'tests/integration/{f}'
    subprocess.check_call(['git', 'mv', src, dst])
    s = open(dst).read()
    s = re.sub(r'^mod common;\n', 'use crate::common;\n', s, flags=re.M)
    s = s.replace('#[path = "../', '#[path = "../../')
    open(dst, 'w').write(s)
    mods.append(name)
if os.path.isdir('tests/common'):
    subprocess.check_call(['git', 'mv', 'tests/common/mod.rs', 'tests/integration/common.rs'])
main = ['//! The integration tests: one binary (each test file a module), so that the library and',
        '//! its dependencies are linked once rather than once per file.', '',
        'mod common;', '']
main += [f'mod {m};' for m in mods]
open('tests/integration/main.rs', 'w').write('\n'.join(main) + '\n')
print(len(mods), 'modules')
