"""The C API as a C or C++ project sees it: linkage, status type, version,
model hash, preset initializers and the per-controller comments.

That every generated .c builds clean with -Wmissing-prototypes and
-Wstrict-prototypes under gcc and clang is checked by the CMake builds of
tests/codegen/test_c_api_examples.py (and under gcc by every build of codegen.compile).
Golden values come from outside the generated C: pyproject.toml, the
model.config presets, model.limits.Status, and a SHA-256 recomputed here
from the files on disk by the rule the header states.
"""

from __future__ import annotations

import hashlib
import re
import shutil
import subprocess
import tomllib

import pytest

from wmr_asmc.codegen import compile as build
from wmr_asmc.codegen import tree
from wmr_asmc.model import config, limits, names

GENERATED = tree.GENERATED

PRINT_PRESETS = r"""
#include <stdio.h>
#include "wmr_controller.h"

int main(void)
{
    wmr_real parameters[WMR_NP_CONTROLLER], gamma[2];
    int index;
    printf("status %d %d %d %d %d\n", WMR_STATUS_OK, WMR_STATUS_NOT_FINITE,
           WMR_STATUS_OUT_OF_RANGE, WMR_STATUS_BAD_OUTPUT, WMR_STATUS_BAD_ARGUMENT);
    printf("null %d\n", (int)wmr_parameters_paper(NULL));
    #define PRINT(preset) \
        printf(#preset " %d %d", (int)wmr_parameters_##preset(parameters), \
               (int)wmr_initial_gamma_##preset(gamma)); \
        for (index = 0; index < WMR_NP_CONTROLLER; ++index) \
            printf(" %.17g", (double)parameters[index]); \
        printf(" %.17g %.17g\n", (double)gamma[0], (double)gamma[1]);
    PRINT(paper)
    PRINT(realistic)
    printf("version %d.%d.%d %s\n", WMR_ASMC_VERSION_MAJOR, WMR_ASMC_VERSION_MINOR,
           WMR_ASMC_VERSION_PATCH, WMR_ASMC_MODEL_HASH);
    return 0;
}
"""


@pytest.fixture(scope="module")
def printed(tmp_path_factory):
    """What the compiled preset/status/version program prints, per precision."""
    folder = tmp_path_factory.mktemp("c_api_header")
    main = folder / "print_presets.c"
    main.write_text(PRINT_PRESETS)
    outputs = {}
    for precision in ("double", "float"):
        binary = build.compile_program(main, [GENERATED / precision / "wmr_controller.c"],
                                       folder / f"print_{precision}", precision)
        done = subprocess.run([str(binary)], capture_output=True, text=True, check=True)
        outputs[precision] = {line.split()[0]: line.split()[1:]
                              for line in done.stdout.splitlines()}
    return outputs


def test_c_api_every_generated_header_has_extern_c_guards():
    headers = sorted(GENERATED.rglob("*.h"))
    assert len(headers) > 30
    for header in headers:
        text = header.read_text()
        assert '#ifdef __cplusplus\nextern "C" {\n#endif' in text, header
        assert text.index('extern "C" {') < text.rindex('} /* extern "C" */'), header


def test_c_api_every_function_source_includes_its_own_header():
    for precision in ("double", "float"):
        for source in sorted((GENERATED / precision).glob("*.c")):
            assert f'#include "{source.stem}.h"' in source.read_text(), source


def test_c_api_status_is_a_named_enum_with_the_model_values(printed):
    header = (GENERATED / "double" / "wmr_controller.h").read_text()
    assert "typedef enum wmr_status {" in header and "} wmr_status;" in header
    for precision in ("double", "float"):
        values = [int(v) for v in printed[precision]["status"]]
        assert values[:4] == [int(limits.Status.OK), int(limits.Status.NOT_FINITE),
                              int(limits.Status.OUT_OF_RANGE), int(limits.Status.BAD_OUTPUT)]
        assert values[4] not in values[:4]
        assert int(printed[precision]["null"][0]) == values[4]
    for kind in ("smc", "asmc"):
        text = (GENERATED / "float" / f"wmr_{kind}_controller.h").read_text()
        for function in ("init", "reset", "step"):
            assert f"wmr_status wmr_{kind}_controller_{function}(" in text


@pytest.mark.parametrize("preset", list(config.PRESETS))
def test_c_api_preset_initializers_equal_the_config_presets(printed, preset):
    chosen = config.from_mapping({"preset": preset})
    expected = chosen.controller_vector() + list(chosen.adaptive.gamma0)
    for precision, relative in (("double", 0.0), ("float", 1e-7)):
        words = printed[precision][preset]
        assert words[:2] == ["0", "0"]
        values = [float(v) for v in words[2:]]
        assert len(values) == len(names.CONTROLLER_PARAMETERS) + 2
        assert values == pytest.approx(expected, rel=relative, abs=0.0)


def test_c_api_version_macros_follow_pyproject(printed):
    version = tomllib.loads((tree.REPOSITORY / "pyproject.toml").read_text())["project"]["version"]
    header = (GENERATED / "wmr_version.h").read_text()
    assert f'#define WMR_ASMC_VERSION "{version}"' in header
    for precision in ("double", "float"):
        assert printed[precision]["version"][0] == version


def _recomputed_hash(root) -> str:
    """The rule of wmr_version.h, written out independently of codegen/model_hash.py."""
    digest = hashlib.sha256()
    for path in sorted(root.glob("*/*.[ch]"), key=lambda p: p.relative_to(root).as_posix()):
        text = path.read_text(encoding="utf-8")
        banner, _, body = text.partition(" */\n")
        if "\n * Model function: " not in banner:
            continue
        digest.update(path.relative_to(root).as_posix().encode() + b"\n" + body.encode())
    return digest.hexdigest()


def test_c_api_model_hash_is_the_stated_sha256_of_the_function_files(printed, tmp_path):
    stated = re.search(r'#define WMR_ASMC_MODEL_HASH "([0-9a-f]{64})"',
                       (GENERATED / "wmr_version.h").read_text()).group(1)
    assert _recomputed_hash(GENERATED) == stated
    assert printed["float"]["version"][1] == stated
    # A change in one Function's C changes the hash; the typed API does not count.
    copy = tmp_path / "generated"
    shutil.copytree(GENERATED, copy)
    api = copy / "double" / "wmr_asmc_controller.c"
    api.write_text(api.read_text() + "\n")
    assert _recomputed_hash(copy) == stated
    step = copy / "double" / "wmr_asmc_step.c"
    step.write_text(step.read_text().replace("return 0;", "return 1;", 1))
    assert _recomputed_hash(copy) != stated


def _member_comments(text: str, struct: str) -> dict[str, str]:
    """Member declaration -> its comment (trailing, else the one just above it)."""
    body = text[text.index(f"typedef struct {struct} {{"):text.index(f"}} {struct};")]
    members, above = {}, ""
    for line in body.splitlines()[1:]:
        code, _, trailing = line.partition("/*")
        if code.strip() and not code.strip().startswith("*"):
            members[code.strip()] = trailing or above
            above = ""
        else:
            above += line
    return members


@pytest.mark.parametrize("precision", ["double", "float"])
def test_c_api_struct_comments_fit_each_controller_and_carry_units(precision):
    folder = GENERATED / precision
    asmc = _member_comments((folder / "wmr_asmc_controller.h").read_text(), "wmr_asmc_controller")
    smc = _member_comments((folder / "wmr_smc_controller.h").read_text(), "wmr_smc_controller")
    output = _member_comments((folder / "wmr_controller.h").read_text(), "wmr_controller_output")
    assert not any("SMC" in comment or "K1" in comment for comment in asmc.values())
    assert "Gamma_hat_1" in asmc["wmr_real gamma_1;"]
    assert "K1" in smc["wmr_real gamma_1;"] and "Gamma_hat" not in smc["wmr_real gamma_1;"]
    # The state, then parameters_checksum, parameters, initial_gamma and ready.
    assert len(asmc) == len(smc) == len(names.CONTROLLER_STATE) + 4
    for members in (asmc, smc, output):
        for member, comment in members.items():
            assert re.search(r"\[[^\]]+\]", comment), f"{member}: no [unit] in {comment!r}"
