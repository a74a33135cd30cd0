# lit configuration of shaderjit's IR tests (docs/testing.md). Run through
# the configured build/test/lit.site.cfg.py, which names the plugin and the
# LLVM tools.
import os

import lit.formats

config.name = "shaderjit"
config.test_format = lit.formats.ShTest(execute_external=False)
config.suffixes = [".ll"]
config.test_source_root = os.path.dirname(__file__)
config.test_exec_root = config.shaderjit_obj_root

# LLVM 19's FileCheck, not and count before anything else on PATH (a
# preinstalled LLVM may have its own).
config.environment["PATH"] = os.pathsep.join(
    [config.llvm_tools_dir, config.environment.get("PATH", "")]
)

# %opt: opt with shaderjit's passes loaded.
config.substitutions.append(
    ("%opt", '"{}" -load-pass-plugin="{}"'.format(config.opt, config.shaderjit_plugin))
)
