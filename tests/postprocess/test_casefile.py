"""Case files: command-line values, a case that extends another (written here, merged by
fibrenet) and the stage names fibrenet gives."""
import os
import tempfile
import tomllib
import unittest
from pathlib import Path

from fibrenet_post import casefile

ROOT = Path(__file__).resolve().parents[2]
FIBRENET = Path(os.environ.get("FIBRENET", ROOT / "build" / "dem" / "fibrenet"))


class CaseFileTest(unittest.TestCase):
    def test_parse_value(self):
        for text, value in (("1e9", 1e9), ("3", 3), ("true", True), ('"10 GPa"', "10 GPa"),
                            ("10 GPa", "10 GPa"), ("[1, 2]", [1, 2]), ("isotropic", "isotropic")):
            self.assertEqual(casefile.parse_value(text), value)

    def test_extending_writes_the_base_and_dotted_keys(self):
        with tempfile.TemporaryDirectory() as d:
            run = Path(d) / "sweep" / "a"
            run.mkdir(parents=True)
            text = casefile.extending(Path(d) / "case.toml", {
                "stages.zd.strain_rate": 20.0, "materials.wall material.density": 8000,
                "domain.hi": [2e-3, 2e-3, 5e-4], "stages.0.furnish.0.length": "2 mm",
                "stages.zd.unload": False, "a": float("inf")}, run)
        self.assertEqual(text.splitlines()[0], 'base = "../../case.toml"')
        self.assertEqual(tomllib.loads(text), {
            "base": "../../case.toml", "stages": {"zd": {"strain_rate": 20.0, "unload": False},
                                                  "0": {"furnish": {"0": {"length": "2 mm"}}}},
            "materials": {"wall material": {"density": 8000}}, "domain": {"hi": [2e-3, 2e-3, 5e-4]},
            "a": float("inf")})

    @unittest.skipUnless(FIBRENET.is_file() and os.access(FIBRENET, os.X_OK),
                         f"no fibrenet program at {FIBRENET}: build it (make), or set FIBRENET")
    def test_stage_names_are_fibrenets(self):
        # the names of a case that extends the demo, given (pull) and derived from the type (the
        # demo's), come from `fibrenet resolve`, not from the file
        with tempfile.TemporaryDirectory() as d:
            case = Path(d) / "case.toml"
            case.write_text(f'base = "{ROOT / "cases" / "demo" / "case.toml"}"\n'
                            '[stages.tensile]\nname = "pull"\n')
            resolved = casefile.resolve(case, [str(FIBRENET)])
            self.assertEqual(casefile.stage_names(resolved),
                             ["generate", "deposit", "press", "bond", "zd_compression", "pull"])
            self.assertNotIn("base", resolved)
            case.write_text(f'base = "{ROOT / "cases" / "demo" / "case.toml"}"\n[stages.zd]\nmax_strain = 1\n')
            with self.assertRaisesRegex(ValueError, r"case.toml:2: key 'stages.zd': the base's stages has no "
                                                    r"entry 'zd'"):
                casefile.resolve(case, [str(FIBRENET)])


if __name__ == "__main__":
    unittest.main()
