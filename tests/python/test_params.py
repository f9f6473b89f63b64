"""Structured parameters from Python: records, record lists, grids and tagged values go through
the kernel's validation (messages naming index and field) and come back from World.params() as
plain dicts and lists. Uses the test plugin choreo_test.params.all."""

import json
import os
import unittest

from helpers import TEST_PLUGINS, TempDirMixin, run_choreo, write_scene

ENV = {"CHOREO_PLUGIN_PATH": os.path.join(TEST_PLUGINS, "params.so")}
HEADER = "import json\nimport choreo\nworld = choreo.World(dt=0.01, ground=None)\n"


class StructuredParamsTest(TempDirMixin, unittest.TestCase):
    def run_scene(self, body):
        scene = write_scene(self.tmp, HEADER + body)
        return run_choreo("run", scene, "--until", "0.01", env=ENV)

    def test_round_trip_through_validation(self):
        r = self.run_scene(
            "h = world.add('choreo_test.params.all', name='all',\n"
            "              keyframes=[{'time': 0}, {'time': 1.5, 'height': 2, 'ease': 'smooth'}],\n"
            "              heights=[[0, 1, 2], [3, 4, 5]],\n"
            "              shape={'polyline': [(0, 0, 0), (1, 0, 0)]})\n"
            "world.run(until=0.01)\n"
            "print('PARAMS ' + json.dumps(h.params()))\n"
            "print('SCHEMA ' + json.dumps(h.schema()))\n")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = {line.split(" ", 1)[0]: json.loads(line.split(" ", 1)[1])
                 for line in r.stdout.splitlines() if line.startswith(("PARAMS ", "SCHEMA "))}
        p = lines["PARAMS"]
        # after prepare, the validated values: every record has every field, the ones not given
        # taking the field's default
        self.assertEqual(p["keyframes"], [{"time": 0.0, "height": 1.0, "ease": "linear"},
                                          {"time": 1.5, "height": 2.0, "ease": "smooth"}])
        # a grid whose rows are three long still is a grid
        self.assertEqual(p["heights"], [[0, 1, 2], [3, 4, 5]])
        self.assertEqual(p["shape"], {"polyline": [[0, 0, 0], [1, 0, 0]]})
        # a parameter not given: the struct's default, validated like a scene value
        self.assertEqual(p["pose"], {"center": [1, 2, 0], "radius": 0.5})
        schema = {s["name"]: s for s in lines["SCHEMA"]}
        self.assertEqual([f["name"] for f in schema["keyframes"]["fields"]], ["time", "height", "ease"])
        self.assertEqual(schema["keyframes"]["count"], {"min": 0, "max": 8})
        self.assertEqual(schema["heights"]["cols"], {"min": 2, "max": 4})
        self.assertEqual([a["name"] for a in schema["shape"]["alternatives"]], ["circle", "polyline"])
        self.assertEqual(schema["shape"]["default"], {"circle": {"center": [0, 0, 0], "radius": 2}})

    def test_bad_record_field(self):
        r = self.run_scene("world.add('choreo_test.params.all',\n"
                           "          keyframes=[{'time': 0}, {'time': 1}, {'time': -1}])\n"
                           "world.run(until=0.01)\n")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("parameter 'keyframes'[2].time = -1 is out of range [0, 1000000] (unit s)", r.stderr)

    def test_misspelt_field_and_tag(self):
        r = self.run_scene("world.add('choreo_test.params.all', keyframes=[{'tme': 0}],\n"
                           "          shape={'circel': {'radius': 1}})\n"
                           "world.run(until=0.01)\n")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("parameter 'keyframes'[0] has no field 'tme'; did you mean 'time'?", r.stderr)
        self.assertIn("parameter 'shape' has the unknown tag 'circel'; expected one of circle|polyline; "
                      "did you mean 'circle'?", r.stderr)

    def test_grid_shape_and_ragged_rows(self):
        r = self.run_scene("world.add('choreo_test.params.all', heights=[[0, 1, 2, 3, 4]])\n"
                           "world.run(until=0.01)\n")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("parameter 'heights' has 5 columns; expected between 2 and 4", r.stderr)
        r = self.run_scene("world.add('choreo_test.params.all', heights=[[0, 1], [2]])\n"
                           "world.run(until=0.01)\n")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("parameter 'heights': row 1 has 1 numbers, row 0 has 2 "
                      "(a grid's rows must be equally long)", r.stderr)

    def test_nested_value_out_of_range(self):
        r = self.run_scene("world.add('choreo_test.params.all', shape={'circle': {'radius': -2}})\n"
                           "world.run(until=0.01)\n")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("parameter 'shape'.circle.radius = -2 is out of range [1e-06, 1000] (unit m)", r.stderr)


if __name__ == "__main__":
    unittest.main()
