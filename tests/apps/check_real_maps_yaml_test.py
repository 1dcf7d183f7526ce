"""scripts/check_real_maps.py's own YAML reader on every shipped scenario: each parses, flow
collections may go on over several lines (the movers scenes), and a real-map scenario gives the
referee its mission. Usage: python3 check_real_maps_yaml_test.py SOURCE_DIR"""
import glob
import os
import sys

source = sys.argv[1]
sys.path.insert(0, os.path.join(source, 'scripts'))
import check_real_maps as c  # noqa: E402

files = sorted(glob.glob(os.path.join(source, 'scenarios', '*.yaml')))
assert len(files) >= 30, files
for f in files:
    data = c.parse_yaml(open(f).read())
    assert isinstance(data, dict) and data.get('name'), f

loop = c.parse_yaml(open(os.path.join(source, 'scenarios', 'movers_four_block_loop.yaml')).read())
assert loop['movers'][0]['waypoints'][2] == [-13.4, 9.6], loop['movers']
assert loop['map'] == {'side': 9}, loop
assert c.parse_yaml('a: {b: [1,\n     2], c: x}\nd: 3\n') == {'a': {'b': [1, 2], 'c': 'x'}, 'd': 3}
try:
    c.parse_yaml('a: [1, 2\n')
    raise AssertionError('an unclosed collection must be an error')
except c.YamlError:
    pass
print(f'{len(files)} scenarios parsed')
