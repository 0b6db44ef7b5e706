"""examples/c and examples/cpp: built with gcc, g++, clang and clang++, through
plain compiler commands and through CMake, and run; the CMake package installed
and found by an outside project with find_package(wmr_asmc).

Each example exits 0 only when every step returned WMR_STATUS_OK and the
simulated robot converged onto the line (position error < 2 cm after 20 s), so
a build that links but computes wrong fails here.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import tomllib
from pathlib import Path

import pytest

from wmr_asmc.codegen import tree
from wmr_asmc.model import config

REPOSITORY = tree.REPOSITORY
EXAMPLES = REPOSITORY / "examples"
#: The generated sources the examples use, as the examples' comments list them.
SOURCES = ["wmr_controller.c", "wmr_asmc_controller.c", "wmr_plant_rk4.c",
           "wmr_reference_line.c"]
TOOLCHAINS = {"gnu": ("gcc", "g++"), "llvm": ("clang", "clang++")}
PRECISIONS = ("double", "float")
#: Strict flags for the examples themselves (float: no silent double).
WARNINGS = ["-Wall", "-Wextra", "-Werror", "-pedantic"]


def run(command, **options) -> subprocess.CompletedProcess:
    done = subprocess.run([str(part) for part in command], capture_output=True, text=True,
                          **options)
    assert done.returncode == 0, f"{' '.join(map(str, command))}\n{done.stdout}\n{done.stderr}"
    return done


def check_example_output(text: str, precision: str, preset: str) -> None:
    """The example's report: its build, no fault, the preset's voltage limit kept."""
    assert f"{precision} build, 1000 Hz" in text, text
    assert "faults 0" in text, text
    largest = re.search(r"largest \|V\| ([0-9.e+-]+) V", text)
    limit = config.from_mapping({"preset": preset}).motor.voltage_limit
    if largest:
        assert 0 < float(largest.group(1)) <= limit * (1 + 1e-6), text


@pytest.mark.parametrize("toolchain", TOOLCHAINS)
@pytest.mark.parametrize("precision", PRECISIONS)
def test_c_api_examples_build_with_plain_compilers_and_run(toolchain, precision, tmp_path):
    cc, cxx = TOOLCHAINS[toolchain]
    folder = tree.GENERATED / precision
    extra = ["-Wdouble-promotion"] if precision == "float" else []
    # The generated C compiled once, as C; each example links it.
    objects = []
    for name in SOURCES:
        objects.append(tmp_path / name.replace(".c", ".o"))
        run([cc, "-std=c99", "-O2", *WARNINGS, *extra, "-c", folder / name, "-o", objects[-1]])
    example_c = tmp_path / "example_c"
    run([cc, "-std=c99", "-O2", *WARNINGS, *extra, f"-I{folder}", EXAMPLES / "c" / "main.c",
         *objects, "-lm", "-o", example_c])
    check_example_output(run([example_c]).stdout, precision, "realistic")
    example_cpp = tmp_path / "example_cpp"
    run([cxx, "-std=c++11", "-O2", *WARNINGS, *extra, f"-I{folder}",
         EXAMPLES / "cpp" / "main.cpp", *objects, "-lm", "-o", example_cpp])
    check_example_output(run([example_cpp]).stdout, precision, "paper")


def cmake_build(source, build, toolchain, *definitions) -> None:
    cc, cxx = TOOLCHAINS[toolchain]
    run(["cmake", "-S", source, "-B", build, f"-DCMAKE_C_COMPILER={cc}",
         f"-DCMAKE_CXX_COMPILER={cxx}", "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON", *definitions])
    run(["cmake", "--build", build, "--parallel", "2"])


@pytest.fixture(scope="module")
def cmake_trees(tmp_path_factory):
    """toolchain -> the checkout's CMake build directory, built on first use."""
    built = {}

    def get(toolchain):
        if toolchain not in built:
            built[toolchain] = tmp_path_factory.mktemp(f"cmake_{toolchain}")
            cmake_build(REPOSITORY, built[toolchain], toolchain)
        return built[toolchain]
    return get


@pytest.mark.parametrize("toolchain", TOOLCHAINS)
def test_c_api_cmake_build_is_strict_and_runs_every_example_under_ctest(cmake_trees, toolchain):
    build = cmake_trees(toolchain)
    # Every generated .c went through the strict flags, prototypes included.
    commands = json.loads((build / "compile_commands.json").read_text())
    compiled = {Path(entry["file"]).resolve(): entry["command"] for entry in commands}
    for precision in PRECISIONS:
        for source in (tree.GENERATED / precision).glob("*.c"):
            command = compiled[source.resolve()]
            assert TOOLCHAINS[toolchain][0] in command
            for flag in ("-Werror", "-Wmissing-prototypes", "-Wstrict-prototypes", "-pedantic"):
                assert flag in command, (source, command)
    done = run(["ctest", "--test-dir", build, "--output-on-failure"])
    assert "100% tests passed, 0 tests failed out of 4" in done.stdout, done.stdout
    for language in ("c", "cpp"):
        for library, precision in (("controller", "double"), ("controller_float", "float")):
            assert f"example_{language}_{library}" in done.stdout
            binary = build / "examples" / language / f"example_{language}_{library}"
            check_example_output(run([binary]).stdout, precision,
                                 "realistic" if language == "c" else "paper")


def test_c_api_installed_package_is_found_by_an_outside_project(cmake_trees, tmp_path):
    build = cmake_trees("gnu")
    prefix = tmp_path / "prefix"
    run(["cmake", "--install", build, "--prefix", prefix])
    version = tomllib.loads((REPOSITORY / "pyproject.toml").read_text())["project"]["version"]
    package = next(prefix.glob("lib*/cmake/wmr_asmc"))
    assert f'set(PACKAGE_VERSION "{version}")' in (package / "wmr_asmcConfigVersion.cmake").read_text()
    for language in ("c", "cpp"):
        outside = tmp_path / f"outside_{language}"
        shutil.copytree(EXAMPLES / language, outside)
        cmake_build(outside, outside / "build", "gnu", f"-DCMAKE_PREFIX_PATH={prefix}")
        cache = (outside / "build" / "CMakeCache.txt").read_text()
        assert f"wmr_asmc_DIR:PATH={package}" in cache
        done = run(["ctest", "--test-dir", outside / "build", "--output-on-failure"])
        assert "100% tests passed, 0 tests failed out of 2" in done.stdout, done.stdout
    # Installed headers are the generated ones; the internal guard stays private.
    header = prefix / "include" / "wmr_asmc" / "float" / "wmr_asmc_controller.h"
    assert header.read_bytes() == (tree.GENERATED / "float" / "wmr_asmc_controller.h").read_bytes()
    assert not (prefix / "include" / "wmr_asmc" / "float" / "wmr_input_guard.h").exists()


def test_c_api_add_subdirectory_gives_the_targets_without_examples(tmp_path):
    project = tmp_path / "robot"
    project.mkdir()
    shutil.copy(EXAMPLES / "c" / "main.c", project / "main.c")
    (project / "CMakeLists.txt").write_text(f"""
cmake_minimum_required(VERSION 3.16)
project(robot LANGUAGES C)
add_subdirectory("{REPOSITORY.as_posix()}" wmr_asmc)
add_executable(robot main.c)
target_link_libraries(robot PRIVATE wmr_asmc::controller_float)
""")
    build = project / "build"
    cc, _ = TOOLCHAINS["gnu"]
    run(["cmake", "-S", project, "-B", build, f"-DCMAKE_C_COMPILER={cc}"])
    cache = (build / "CMakeCache.txt").read_text()
    # Inside another project the examples and the -Werror flags stay off.
    assert "WMR_ASMC_BUILD_EXAMPLES:BOOL=OFF" in cache and "WMR_ASMC_STRICT:BOOL=OFF" in cache
    run(["cmake", "--build", build, "--parallel", "2", "--target", "robot"])
    check_example_output(run([build / "robot"]).stdout, "float", "realistic")
    assert not (build / "wmr_asmc" / "examples").exists()
