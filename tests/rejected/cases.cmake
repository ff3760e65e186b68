# Rejected inputs (issue #6): every case is one row of docs/rejected-inputs.md and one CTest
# test, rejected.<tool>.<case> (label `rejected`). How a case runs and what it must show:
# lib.cmake. The table: make-table.sh (it runs the cases; rejected.table checks it lists them).
#
#   rejected_case(<tool>.<case>
#     [FILES file...]                 copied from inputs/
#     [MAKE file FROM base            made from inputs/base by
#        [SET path=json ...]            setting a member (path "a.b.0"; any JSON text: NaN, 1e999)
#        [REMOVE path ...]              removing one
#        [REPLACE old new]              replacing text (the first occurrence)
#        [TRUNCATE bytes] [APPEND text]]
#     [SETUP "sh commands"]           run in the case's directory first
#     RUN "command line"              run there by sh, the tools on PATH
#     [EXIT 1]                        1: a rejected input, 2: usage, 0: --help
#     EXPECT "regex"                  the first line of stderr (naming the field)
#     [INPUT "text"]                  the table's description of the input (else from MAKE)
#     [NORMALIZE regex replacement]   for the table: what depends on the machine
#     [SKIP_IF_WRITABLE dir]          skip when this process may write to dir (root)
#     [NEEDS_MEMORY_LIMIT])           skip unless run under the address-space limit (not ASan)
#
# Inputs: good.weights.json (a tiny trained double-integrator model, width 2), good.config.json
# (its config), good.checkpoint.json (a checkpoint of that config at its start),
# good.scenario.json (a 0.5 s closed loop of good.weights.json), good.pinc-config.json.

# ---------------------------------------------------------------------------------------------
# hion-codegen: weights file -> header

set(cg "hion-codegen w.json -o out.hpp")
set(cgerr "^hion-codegen: error: w\\.json: ")

rejected_case(hion-codegen.not-json FILES not-json.txt RUN "hion-codegen not-json.txt -o out.hpp"
  INPUT "a line of text"
  EXPECT [=[^hion-codegen: error: not-json\.txt: \(top level\): not valid JSON at byte 1]=])
rejected_case(hion-codegen.empty FILES empty.json RUN "hion-codegen empty.json -o out.hpp"
  INPUT "an empty file"
  EXPECT [=[^hion-codegen: error: empty\.json: \(top level\): not valid JSON at byte 1: .*end of input]=])
rejected_case(hion-codegen.truncated MAKE w.json FROM good.weights.json TRUNCATE 1500 RUN "${cg}"
  EXPECT "${cgerr}provenance\\.config\\.problem\\.cost: not valid JSON at byte 1501: .*end of input")
rejected_case(hion-codegen.trailing-content MAKE w.json FROM good.weights.json APPEND "{}" RUN "${cg}"
  EXPECT "${cgerr}\\(top level\\): not valid JSON at byte 3165: .*expected end of input")
rejected_case(hion-codegen.deep-nesting FILES deep.json RUN "hion-codegen deep.json -o out.hpp"
  INPUT "100 nested arrays"
  EXPECT [=[^hion-codegen: error: deep\.json: (\[0\])+: nested deeper than 64 levels]=])
rejected_case(hion-codegen.top-level-array MAKE w.json FROM empty.json APPEND "[1, 2]" RUN "${cg}"
  EXPECT "${cgerr}\\(top level\\): expected an object; found an array of 2 elements")
rejected_case(hion-codegen.duplicate-key MAKE w.json FROM good.weights.json
  REPLACE [["horizon": 2.0,]] [["horizon": 2.0, "horizon": 3.0,]] RUN "${cg}"
  EXPECT "${cgerr}problem\\.horizon: duplicate field")
rejected_case(hion-codegen.nan-literal MAKE w.json FROM good.weights.json
  REPLACE 0.3778568928412795 NaN RUN "${cg}"
  EXPECT "${cgerr}state_generator\\.params\\[0\\]: not valid JSON at byte [0-9]+: .*invalid literal")
rejected_case(hion-codegen.infinity-literal MAKE w.json FROM good.weights.json
  REPLACE 0.3778568928412795 Infinity RUN "${cg}"
  EXPECT "${cgerr}state_generator\\.params\\[0\\]: not valid JSON at byte [0-9]+: .*invalid literal")
rejected_case(hion-codegen.overflowing-literal MAKE w.json FROM good.weights.json
  REPLACE 0.3778568928412795 1e999 RUN "${cg}"
  EXPECT "${cgerr}state_generator\\.params\\[0\\]: number out of range at byte [0-9]+")
rejected_case(hion-codegen.config-not-weights MAKE w.json FROM good.config.json RUN "${cg}"
  EXPECT "${cgerr}format: expected \"hion-weights\"; found \"hion-config\" \\(this is a training config, not a weights file\\)")
rejected_case(hion-codegen.missing-format MAKE w.json FROM good.weights.json REMOVE format RUN "${cg}"
  EXPECT "${cgerr}format: required field is missing; expected \"hion-weights\"")
rejected_case(hion-codegen.unsupported-version MAKE w.json FROM good.weights.json SET version=2 RUN "${cg}"
  EXPECT "${cgerr}version: unsupported version 2 \\(this build reads version 1\\)")
rejected_case(hion-codegen.version-not-a-number MAKE w.json FROM good.weights.json SET [[version="1"]]
  RUN "${cg}" EXPECT "${cgerr}version: expected an integer \\(this build reads version 1\\); found \"1\"")
rejected_case(hion-codegen.unknown-field MAKE w.json FROM good.weights.json SET [[comment="hi"]]
  RUN "${cg}" EXPECT "${cgerr}comment: unknown field \\(known: format, version, problem, ")
rejected_case(hion-codegen.missing-generator MAKE w.json FROM good.weights.json REMOVE state_generator
  RUN "${cg}" EXPECT "${cgerr}state_generator: required field is missing")
rejected_case(hion-codegen.missing-system MAKE w.json FROM good.weights.json REMOVE problem.system
  RUN "${cg}" EXPECT "${cgerr}problem\\.system: required field is missing; a problem must name its system")
rejected_case(hion-codegen.horizon-a-string MAKE w.json FROM good.weights.json SET [[problem.horizon="2"]]
  RUN "${cg}" EXPECT "${cgerr}problem\\.horizon: expected a number; found \"2\"")
rejected_case(hion-codegen.params-null MAKE w.json FROM good.weights.json SET state_generator.params=null
  RUN "${cg}" EXPECT "${cgerr}state_generator\\.params: expected an array; found null")
rejected_case(hion-codegen.param-a-string MAKE w.json FROM good.weights.json
  REPLACE 0.3778568928412795 [["0.37"]] RUN "${cg}"
  EXPECT "${cgerr}state_generator\\.params\\[0\\]: expected a number; found \"0\\.37\"")
rejected_case(hion-codegen.params-count MAKE w.json FROM good.weights.json REMOVE state_generator.params.0
  RUN "${cg}" EXPECT "${cgerr}state_generator\\.params: expected 15 numbers for width 2, depth 1, blocks 0; found 14")
rejected_case(hion-codegen.state-weight-length MAKE w.json FROM good.weights.json
  SET problem.cost.state_weight=[0,1,2] RUN "${cg}"
  EXPECT "${cgerr}problem\\.cost\\.state_weight: expected 2 numbers \\(one per state of double_integrator\\); found 3")
rejected_case(hion-codegen.invariant-length MAKE w.json FROM good.weights.json
  SET problem.invariant=[true,true] RUN "${cg}"
  EXPECT "${cgerr}problem\\.invariant: expected 1 boolean")
rejected_case(hion-codegen.unknown-system MAKE w.json FROM good.weights.json SET [[problem.system="pendulum"]]
  RUN "${cg}" EXPECT "${cgerr}problem\\.system: unknown system \"pendulum\" \\(known: ")
rejected_case(hion-codegen.system-name-injection MAKE w.json FROM good.weights.json
  SET [[problem.system="double_integrator\n#include \"evil.h\""]] RUN "${cg}"
  EXPECT "${cgerr}problem\\.system: unknown system ")
rejected_case(hion-codegen.constant-name-injection MAKE w.json FROM good.weights.json
  SET [[problem.constants={"k*/ #include <evil.h>": 1}]] RUN "${cg}"
  EXPECT "${cgerr}problem\\.constants\\.k\\*/ #include <evil\\.h>: unknown constant of double_integrator \\(it has none\\)")
rejected_case(hion-codegen.unknown-cost-field MAKE w.json FROM good.weights.json
  SET problem.cost.state_weigth=[0,1] RUN "${cg}"
  EXPECT "${cgerr}problem\\.cost\\.state_weigth: unknown field \\(known: referenced, state_weight, ")
rejected_case(hion-codegen.negative-weight MAKE w.json FROM good.weights.json
  SET problem.cost.control_weight=[-0.5] RUN "${cg}"
  EXPECT "${cgerr}problem\\.cost\\.control_weight\\[0\\]: expected a number >= 0; found -0\\.5")
rejected_case(hion-codegen.absurd-width MAKE w.json FROM good.weights.json
  SET state_generator.width=1000000000 RUN "${cg}"
  EXPECT "${cgerr}state_generator\\.width: expected an integer in \\[2, 4096\\]; found 1000000000")
rejected_case(hion-codegen.absurd-parameter-count MAKE w.json FROM good.weights.json
  SET state_generator.width=4096 state_generator.depth=64 state_generator.blocks=64 RUN "${cg}"
  EXPECT "${cgerr}state_generator: width 4096, depth 64, blocks 64 give [0-9]+ parameters for double_integrator; at most 100000000 are supported")
rejected_case(hion-codegen.width-not-an-integer MAKE w.json FROM good.weights.json
  SET state_generator.width=2.5 RUN "${cg}"
  EXPECT "${cgerr}state_generator\\.width: expected an integer; found 2\\.5")
rejected_case(hion-codegen.provenance-problem-tampered MAKE w.json FROM good.weights.json
  SET provenance.config.problem.horizon=3.0 RUN "${cg}"
  EXPECT "${cgerr}provenance\\.config\\.problem\\.horizon: is 3\\.0 but problem\\.horizon is 2\\.0; a weights file must record the config")
rejected_case(hion-codegen.provenance-architecture-tampered MAKE w.json FROM good.weights.json
  SET provenance.config.costate_network.width=3 RUN "${cg}"
  EXPECT "${cgerr}provenance\\.config\\.costate_network: width 3, depth 1, blocks 0 differs from costate_generator")
rejected_case(hion-codegen.provenance-missing MAKE w.json FROM good.weights.json REMOVE provenance
  RUN "${cg}" EXPECT "${cgerr}provenance: required field is missing")
# Issue #14 class 8: nlohmann's lexer ended the input at a NUL byte.
rejected_case(hion-codegen.nul-after-document MAKE w.json FROM good.weights.json
  SETUP [[printf '\000{}' >> w.json]] INPUT "`good.weights.json`, then a NUL byte and `{}`" RUN "${cg}"
  EXPECT "${cgerr}\\(top level\\): not valid JSON at byte 3165: a NUL byte \\(JSON text holds none. in a string write .u0000\\) after the document. nothing but white space")
rejected_case(hion-codegen.nul-inside-document MAKE w.json FROM good.weights.json TRUNCATE 1500
  SETUP [[printf '\000' >> w.json]] INPUT "`good.weights.json`, its first 1500 bytes, then a NUL byte" RUN "${cg}"
  EXPECT "${cgerr}provenance\\.config\\.problem\\.cost: not valid JSON at byte 1501: a NUL byte")
rejected_case(hion-codegen.missing-input RUN "hion-codegen missing.json -o out.hpp"
  INPUT "no such file"
  EXPECT [=[^hion-codegen: error: missing\.json: cannot open: No such file or directory]=])
# Issue #14 class 4: inputs that are not regular files, or too large, are refused before any
# work (a FIFO blocked the tools, /dev/zero filled their memory; a 65 MiB sparse file stands for
# any input larger than the 64 MiB every reader takes).
rejected_case(hion-codegen.input-is-a-fifo SETUP "mkfifo w.json" RUN "${cg}" INPUT "a FIFO without a writer"
  EXPECT "${cgerr}is not a regular file \\(a FIFO\\)")
rejected_case(hion-codegen.input-is-dev-zero RUN "hion-codegen /dev/zero -o out.hpp" INPUT "/dev/zero"
  EXPECT [=[^hion-codegen: error: /dev/zero: is not a regular file \(a character device\)]=])
rejected_case(hion-codegen.input-too-large SETUP "truncate -s 65M w.json" RUN "${cg}"
  INPUT "a sparse file of 65 MiB"
  EXPECT "${cgerr}is larger than 64 MiB, the most a weights file may be")
# A document within the size limit whose tree would not fit the memory there is (here the
# harness's 512 MiB address space): 15 MB of empty objects, a ~700 MB tree by the estimate.
rejected_case(hion-codegen.tree-too-large
  SETUP "(printf '['; yes '{},' | head -n 5000000 | tr -d '\\n'; printf '{}]') > w.json" RUN "${cg}"
  INPUT "15 MB of empty objects" NEEDS_MEMORY_LIMIT
  NORMALIZE "more than the [0-9.e+]+ [GM]B this process may use \\([a-z -]+\\)" "more than the M GB this process may use (its limit)"
  EXPECT "${cgerr}\\(top level\\): reading this 15 MB document needs about [0-9.]+ MB of memory, more than the [0-9.e+]+ [GM]B this process may use \\((physical memory|ulimit -v)\\)")
rejected_case(hion-train.config-too-large SETUP "truncate -s 2M c.json" RUN "hion-train c.json -o out.json"
  INPUT "a sparse file of 2 MiB"
  EXPECT "^hion-train: error: c\\.json: is larger than 1 MiB, the most a training config may be")
rejected_case(hion-train.config-is-a-fifo SETUP "mkfifo c.json" RUN "hion-train c.json -o out.json"
  INPUT "a FIFO without a writer"
  EXPECT [=[^hion-train: error: c\.json: is not a regular file \(a FIFO\)]=])
rejected_case(hion-sim.scenario-is-dev-zero RUN "hion-sim /dev/zero -o out" INPUT "/dev/zero"
  EXPECT [=[^hion-sim: error: /dev/zero: is not a regular file \(a character device\)]=])
rejected_case(hion-codegen.input-is-a-directory SETUP "mkdir d" RUN "hion-codegen d -o out.hpp"
  INPUT "a directory"
  EXPECT [=[^hion-codegen: error: d: is a directory]=])
# Misuse of the command line and of the output.
rejected_case(hion-codegen.unknown-flag FILES good.weights.json EXIT 2
  RUN "hion-codegen good.weights.json -o out.hpp --scaler float"
  EXPECT [=[^hion-codegen: error: unknown option '--scaler' \(hion-codegen --help shows the usage\)]=])
rejected_case(hion-codegen.missing-output-value FILES good.weights.json EXIT 2
  RUN "hion-codegen good.weights.json -o"
  EXPECT [=[^hion-codegen: error: -o: missing the header file name]=])
rejected_case(hion-codegen.no-output FILES good.weights.json EXIT 2 RUN "hion-codegen good.weights.json"
  EXPECT [=[^hion-codegen: error: no output header given \(-o HEADER\)]=])
rejected_case(hion-codegen.bad-scalar FILES good.weights.json EXIT 2
  RUN "hion-codegen good.weights.json -o out.hpp --scalar half"
  EXPECT [=[^hion-codegen: error: --scalar: expected float or double; found 'half']=])
rejected_case(hion-codegen.bad-derivatives FILES good.weights.json EXIT 2
  RUN "hion-codegen good.weights.json -o out.hpp --derivatives 1x"
  EXPECT [=[^hion-codegen: error: --derivatives: expected an integer in \[k, [0-9]+\]]=])
rejected_case(hion-codegen.derivatives-below-order FILES good.weights.json
  RUN "hion-codegen good.weights.json -o out.hpp --derivatives 1"
  EXPECT [=[^hion-codegen: error: good\.weights\.json: --derivatives: expected an integer in \[2, [0-9]+\] for double_integrator]=])
rejected_case(hion-codegen.flag-twice FILES good.weights.json EXIT 2
  RUN "hion-codegen good.weights.json -o out.hpp --costate --costate"
  EXPECT [=[^hion-codegen: error: --costate: given twice]=])
rejected_case(hion-codegen.namespace-injection FILES good.weights.json EXIT 2
  RUN [[hion-codegen good.weights.json -o out.hpp --namespace 'x; system("rm -rf /"); //']]
  EXPECT [=[^hion-codegen: error: --namespace: 'x; system\("rm -rf /"\); //' is not a valid namespace name: character ';']=])
rejected_case(hion-codegen.namespace-comment-injection FILES good.weights.json EXIT 2
  RUN [[hion-codegen good.weights.json -o out.hpp --namespace 'a */ #include <evil.h> /*']]
  EXPECT [=[^hion-codegen: error: --namespace: 'a \*/ #include <evil\.h> /\*' is not a valid namespace name: character ' ']=])
rejected_case(hion-codegen.namespace-newline FILES good.weights.json EXIT 2
  RUN [[hion-codegen good.weights.json -o out.hpp --namespace "$(printf 'a\n#define x')"]]
  EXPECT [=[^hion-codegen: error: --namespace: 'a\?#define x' is not a valid namespace name]=])
rejected_case(hion-codegen.namespace-keyword FILES good.weights.json EXIT 2
  RUN "hion-codegen good.weights.json -o out.hpp --namespace app::class"
  EXPECT [=[^hion-codegen: error: --namespace: 'app::class' is not a valid namespace name]=])
rejected_case(hion-codegen.namespace-digit FILES good.weights.json EXIT 2
  RUN "hion-codegen good.weights.json -o out.hpp --namespace 9lives"
  EXPECT [=[^hion-codegen: error: --namespace: '9lives' is not a valid namespace name]=])
rejected_case(hion-codegen.namespace-std FILES good.weights.json EXIT 2
  RUN "hion-codegen good.weights.json -o out.hpp --namespace std::hion"
  EXPECT [=[^hion-codegen: error: --namespace: 'std::hion' is not a valid namespace name: 'std' is the standard library's namespace]=])
# Issue #14 class 7: names that would break the header (tests/codegen/codegen_namespace_compile.cmake
# compiles every accepted class of name and shows that each of these breaks a header).
set(cgns "hion-codegen good.weights.json -o out.hpp --namespace")
set(cgnserr "^hion-codegen: error: --namespace: ")
rejected_case(hion-codegen.namespace-macro-NAN FILES good.weights.json EXIT 2 RUN "${cgns} NAN"
  EXPECT "${cgnserr}'NAN' is not a valid namespace name: 'NAN' is a macro of the standard library")
rejected_case(hion-codegen.namespace-macro-NULL FILES good.weights.json EXIT 2 RUN "${cgns} ctrl::NULL"
  EXPECT "${cgnserr}'ctrl::NULL' is not a valid namespace name: 'NULL' is a macro")
rejected_case(hion-codegen.namespace-macro-assert FILES good.weights.json EXIT 2 RUN "${cgns} assert"
  EXPECT "${cgnserr}'assert' is not a valid namespace name: 'assert' is a macro")
rejected_case(hion-codegen.namespace-macro-linux FILES good.weights.json EXIT 2 RUN "${cgns} linux"
  EXPECT "${cgnserr}'linux' is not a valid namespace name: 'linux' is a macro of the standard library or the compiler")
rejected_case(hion-codegen.namespace-macro-M_PI FILES good.weights.json EXIT 2 RUN "${cgns} M_PI"
  EXPECT "${cgnserr}'M_PI' is not a valid namespace name: 'M_PI' is in a family of names reserved for macros: M_")
rejected_case(hion-codegen.namespace-macro-EDOM FILES good.weights.json EXIT 2 RUN "${cgns} EDOM"
  EXPECT "${cgnserr}'EDOM' is not a valid namespace name: 'EDOM' is in a family of names reserved for macros: E followed")
rejected_case(hion-codegen.namespace-c-function FILES good.weights.json EXIT 2 RUN "${cgns} exp"
  EXPECT "${cgnserr}'exp' is not a valid namespace name: 'exp' is a function or type the C library declares at global scope")
rejected_case(hion-codegen.namespace-std-nested FILES good.weights.json EXIT 2 RUN "${cgns} app::std"
  EXPECT "${cgnserr}'app::std' is not a valid namespace name: 'std' is the standard library's namespace")
rejected_case(hion-codegen.namespace-generated-name FILES good.weights.json EXIT 2 RUN "${cgns} ctrl::Scalar"
  EXPECT "${cgnserr}'ctrl::Scalar' is not a valid namespace name: 'Scalar' is a name the generated header declares")
rejected_case(hion-codegen.namespace-runtime-name FILES good.weights.json EXIT 2
  RUN "${cgns} hion::RecedingController"
  EXPECT "${cgnserr}'hion::RecedingController' is not a valid namespace name: hion::RecedingController could be a name of the runtime")
# Issue #27: names every program or the C library holds at global scope
# (tests/codegen/namespace_globals_test.py asks the compilers for all of them).
rejected_case(hion-codegen.namespace-main FILES good.weights.json EXIT 2 RUN "${cgns} main"
  EXPECT "${cgnserr}'main' is not a valid namespace name: 'main' is the program's own function at global scope")
rejected_case(hion-codegen.namespace-c-library-system FILES good.weights.json EXIT 2 RUN "${cgns} system::controller"
  EXPECT "${cgnserr}'system::controller' is not a valid namespace name: 'system' is a function or type the C library declares at global scope")
rejected_case(hion-codegen.namespace-posix-type FILES good.weights.json EXIT 2 RUN "${cgns} state_t"
  EXPECT "${cgnserr}'state_t' is not a valid namespace name: 'state_t' is a function or type the C library declares at global scope \\(POSIX reserves the names ending in _t")
rejected_case(hion-codegen.namespace-std-digits FILES good.weights.json EXIT 2 RUN "${cgns} std2"
  EXPECT "${cgnserr}'std2' is reserved for the standard library")
rejected_case(hion-codegen.namespace-too-deep FILES good.weights.json EXIT 2
  RUN "${cgns} a::a::a::a::a::a::a::a::a::a::a::a::a::a::a::a::a"
  EXPECT "${cgnserr}'a(::a)+' nests more than 16 namespaces")
rejected_case(hion-codegen.namespace-identifier-too-long FILES good.weights.json EXIT 2
  RUN "${cgns} a234567890123456789012345678901234567890123456789012345678901234"
  EXPECT "${cgnserr}'a[0-9]+' is not a valid namespace name: 'a234567890123456[.][.][.]' has 64 characters. at most 63 per identifier")
rejected_case(hion-codegen.output-is-the-input FILES good.weights.json EXIT 2
  RUN "hion-codegen good.weights.json -o ./good.weights.json"
  EXPECT [=[^hion-codegen: error: the output '\./good\.weights\.json' is the weights file itself]=])
rejected_case(hion-codegen.output-is-a-directory FILES good.weights.json SETUP "mkdir out.hpp"
  RUN "hion-codegen good.weights.json -o out.hpp"
  EXPECT [=[^hion-codegen: error: out\.hpp: is a directory]=])
rejected_case(hion-codegen.output-is-a-fifo FILES good.weights.json SETUP "mkfifo out.hpp"
  RUN "hion-codegen good.weights.json -o out.hpp"
  EXPECT [=[^hion-codegen: error: out\.hpp: not a regular file]=])
rejected_case(hion-codegen.output-directory-missing FILES good.weights.json
  RUN "hion-codegen good.weights.json -o missing/out.hpp"
  EXPECT [=[^hion-codegen: error: missing/out\.hpp: cannot create a temporary file in missing/: No such file or directory]=])
rejected_case(hion-codegen.output-under-a-file FILES good.weights.json
  RUN "hion-codegen good.weights.json -o good.weights.json/out.hpp"
  EXPECT [=[^hion-codegen: error: good\.weights\.json/out\.hpp: cannot create a temporary file in good\.weights\.json/: Not a directory]=])
rejected_case(hion-codegen.output-not-a-file-name FILES good.weights.json
  RUN "hion-codegen good.weights.json -o include/"
  EXPECT [=[^hion-codegen: error: include/: not a file name$]=])
rejected_case(hion-codegen.output-in-proc FILES good.weights.json
  RUN "hion-codegen good.weights.json -o /proc/hion-rejected.hpp"
  EXPECT [=[^hion-codegen: error: /proc/hion-rejected\.hpp: cannot create a temporary file in /proc/]=])
rejected_case(hion-codegen.output-read-only FILES good.weights.json SETUP "mkdir ro && chmod 555 ro"
  SKIP_IF_WRITABLE ro INPUT "`ro/` of mode 0555" RUN "hion-codegen good.weights.json -o ro/out.hpp"
  EXPECT [=[^hion-codegen: error: ro/out\.hpp: cannot create a temporary file in ro/: Permission denied]=])
rejected_case(hion-codegen.existing-header-kept MAKE w.json FROM good.weights.json TRUNCATE 100
  SETUP "echo '// the previous header' > out.hpp" RUN "${cg}"
  INPUT "a truncated weights file; `out.hpp` exists and must stay as it was"
  EXPECT "${cgerr}.*not valid JSON")
rejected_case(hion-codegen.help EXIT 0 RUN "hion-codegen --help" INPUT "" EXPECT "")

# ---------------------------------------------------------------------------------------------
# hion-train: config (and --init weights, --resume checkpoint) -> weights

set(tr "hion-train c.json -o out.json")
set(trerr "^hion-train: error: c\\.json: ")

rejected_case(hion-train.not-json FILES not-json.txt RUN "hion-train not-json.txt -o out.json"
  INPUT "a line of text"
  EXPECT [=[^hion-train: error: not-json\.txt: \(top level\): not valid JSON at byte 1]=])
rejected_case(hion-train.empty FILES empty.json RUN "hion-train empty.json -o out.json"
  INPUT "an empty file"
  EXPECT [=[^hion-train: error: empty\.json: \(top level\): not valid JSON at byte 1]=])
rejected_case(hion-train.truncated MAKE c.json FROM good.config.json TRUNCATE 200 RUN "${tr}"
  EXPECT "${trerr}problem: not valid JSON at byte 201: .*end of input")
rejected_case(hion-train.duplicate-key MAKE c.json FROM good.config.json
  REPLACE [["seed": 1]] [["seed": 1, "seed": 2]] RUN "${tr}"
  EXPECT "${trerr}seed: duplicate field")
rejected_case(hion-train.nan-literal MAKE c.json FROM good.config.json
  REPLACE [["horizon": 2]] [["horizon": NaN]] RUN "${tr}"
  EXPECT "${trerr}problem\\.horizon: not valid JSON at byte [0-9]+: .*invalid literal")
rejected_case(hion-train.infinity-literal MAKE c.json FROM good.config.json
  REPLACE [["horizon": 2]] [["horizon": -Infinity]] RUN "${tr}"
  EXPECT "${trerr}problem\\.horizon: not valid JSON at byte [0-9]+")
rejected_case(hion-train.overflowing-literal MAKE c.json FROM good.config.json
  REPLACE [["horizon": 2]] [["horizon": 1e999]] RUN "${tr}"
  EXPECT "${trerr}problem\\.horizon: number out of range at byte [0-9]+")
rejected_case(hion-train.weights-not-config MAKE c.json FROM good.weights.json RUN "${tr}"
  EXPECT "${trerr}format: expected \"hion-config\"; found \"hion-weights\" \\(this is a weights file, not a training config\\)")
rejected_case(hion-train.unsupported-version MAKE c.json FROM good.config.json SET version=2 RUN "${tr}"
  EXPECT "${trerr}version: unsupported version 2 \\(this build reads version 1\\)")
rejected_case(hion-train.unknown-field MAKE c.json FROM good.config.json SET checkpoint_second=5
  RUN "${tr}" EXPECT "${trerr}checkpoint_second: unknown field \\(known: ")
rejected_case(hion-train.missing-problem MAKE c.json FROM good.config.json REMOVE problem
  RUN "${tr}" EXPECT "${trerr}problem: required field is missing")
rejected_case(hion-train.missing-cost MAKE c.json FROM good.config.json REMOVE problem.cost
  RUN "${tr}" EXPECT "${trerr}problem\\.cost: required field is missing")
rejected_case(hion-train.missing-referenced MAKE c.json FROM good.config.json REMOVE problem.cost.referenced
  RUN "${tr}" EXPECT "${trerr}problem\\.cost\\.referenced: required field is missing")
rejected_case(hion-train.unknown-system MAKE c.json FROM good.config.json SET [[problem.system="cartpole"]]
  RUN "${tr}" EXPECT "${trerr}problem\\.system: unknown system \"cartpole\" \\(known: ")
rejected_case(hion-train.unknown-constant MAKE c.json FROM good.config.json
  SET [[problem.system="van_der_pol"]] [[problem.constants={"mu\n#define x": 1}]] RUN "${tr}"
  EXPECT "${trerr}problem\\.constants\\.\"mu\\\\n#define x\": unknown constant of van_der_pol \\(known: mu\\)")
rejected_case(hion-train.unknown-cost-field MAKE c.json FROM good.config.json
  SET problem.cost.control_weigth=[1] RUN "${tr}"
  EXPECT "${trerr}problem\\.cost\\.control_weigth: unknown field")
rejected_case(hion-train.unknown-control-origin MAKE c.json FROM good.config.json
  SET [[problem.cost.control_origin="rest"]] RUN "${tr}"
  EXPECT "${trerr}problem\\.cost\\.control_origin: expected \"zero\" or \"equilibrium\"; found \"rest\"")
rejected_case(hion-train.negative-relative-to-rest MAKE c.json FROM good.config.json
  SET [[residual_weights={"relative_to_rest": -0.01}]] RUN "${tr}"
  EXPECT "${trerr}residual_weights\\.relative_to_rest: expected a number >= 0; found -0\\.01")
rejected_case(hion-train.system-not-a-string MAKE c.json FROM good.config.json SET problem.system=3
  RUN "${tr}" EXPECT "${trerr}problem\\.system: expected a string; found 3")
rejected_case(hion-train.horizon-zero MAKE c.json FROM good.config.json SET problem.horizon=0
  RUN "${tr}" EXPECT "${trerr}problem\\.horizon: expected a number of seconds in \\[0\\.001, 10000\\]")
rejected_case(hion-train.horizon-near-zero MAKE c.json FROM good.config.json SET problem.horizon=1e-300
  RUN "${tr}" EXPECT "${trerr}problem\\.horizon: expected a number of seconds in \\[0\\.001, 10000\\] \\(from the firmware's 1 ms tick to 10\\^4 s\\); found 1e-300")
rejected_case(hion-train.horizon-absurd MAKE c.json FROM good.config.json SET problem.horizon=1e300
  RUN "${tr}" EXPECT "${trerr}problem\\.horizon: expected a number of seconds in \\[0\\.001, 10000\\]")
rejected_case(hion-train.nul-after-document MAKE c.json FROM good.config.json
  SETUP [[printf '\000garbage' >> c.json]] INPUT "`good.config.json`, then a NUL byte and `garbage`" RUN "${tr}"
  EXPECT "${trerr}\\(top level\\): not valid JSON at byte [0-9]+: a NUL byte .* after the document")
rejected_case(hion-train.resume-nul-after-document FILES good.config.json MAKE ck.json FROM good.checkpoint.json
  SETUP [[printf '\000' >> ck.json]] INPUT "`good.checkpoint.json`, then a NUL byte"
  RUN "hion-train good.config.json -o out.json --resume ck.json"
  EXPECT [=[^hion-train: error: ck\.json: \(top level\): not valid JSON at byte [0-9]+: a NUL byte .* after the document]=])
rejected_case(hion-train.seed-negative MAKE c.json FROM good.config.json SET seed=-1
  RUN "${tr}" EXPECT "${trerr}seed: expected an integer in \\[0, 2\\^64 - 1\\]; found -1")
rejected_case(hion-train.threads-zero MAKE c.json FROM good.config.json SET threads=0
  RUN "${tr}" EXPECT "${trerr}threads: expected an integer in \\[1, 1024\\]; found 0")
rejected_case(hion-train.checkpoint-seconds-zero MAKE c.json FROM good.config.json
  SET checkpoint_seconds=0 RUN "${tr}"
  EXPECT "${trerr}checkpoint_seconds: expected a number > 0; found 0")
rejected_case(hion-train.all-weights-zero MAKE c.json FROM good.config.json
  SET problem.cost.state_weight=[0,0] problem.cost.control_weight=[0] RUN "${tr}"
  EXPECT "${trerr}problem\\.cost: every weight is zero, so the problem has nothing to minimise")
rejected_case(hion-train.state-weight-length MAKE c.json FROM good.config.json
  SET problem.cost.state_weight=[1] RUN "${tr}"
  EXPECT "${trerr}problem\\.cost\\.state_weight: expected 2 numbers \\(one per state of double_integrator\\); found 1")
rejected_case(hion-train.referenced-out-of-range MAKE c.json FROM good.config.json
  SET problem.cost.referenced=[2] RUN "${tr}"
  EXPECT "${trerr}problem\\.cost\\.referenced\\[0\\]: expected a state index of double_integrator in \\[0, 1\\]; found 2")
rejected_case(hion-train.two-references MAKE c.json FROM good.config.json
  SET problem.cost.referenced=[0,1] RUN "${tr}"
  EXPECT "${trerr}problem\\.cost\\.referenced: this build supports exactly 1 referenced state; found 2")
rejected_case(hion-train.observed-length MAKE c.json FROM good.config.json
  SET [[problem.sampling={"observed": [{"uniform": [-1, 1]}]}]] RUN "${tr}"
  EXPECT "${trerr}problem\\.sampling\\.observed: expected 2 distributions \\(one per state of double_integrator\\); found 1")
rejected_case(hion-train.unknown-distribution MAKE c.json FROM good.config.json
  SET [[problem.sampling={"reference_noise": [{"cauchy": [0, 1]}]}]] RUN "${tr}"
  EXPECT "${trerr}problem\\.sampling\\.reference_noise\\[0\\]\\.cauchy: unknown distribution \\(known: uniform, normal\\)")
rejected_case(hion-train.empty-interval MAKE c.json FROM good.config.json
  SET [[problem.sampling={"reference_noise": [{"uniform": [1, 1]}]}]] RUN "${tr}"
  EXPECT "${trerr}problem\\.sampling\\.reference_noise\\[0\\]\\.uniform: expected lo < hi; found \\[1\\.0, 1\\.0\\]")
rejected_case(hion-train.invariant-not-allowed MAKE c.json FROM good.config.json
  SET [[problem.system="van_der_pol"]] problem.invariant=[true] RUN "${tr}"
  EXPECT "${trerr}problem\\.invariant\\[0\\]: the dynamics of van_der_pol depend on primitive 0, so it cannot be invariant")
rejected_case(hion-train.control-bounds-disordered MAKE c.json FROM good.config.json
  SET [[problem.control_bounds={"min": [2], "max": [1]}]] RUN "${tr}"
  EXPECT "${trerr}problem\\.control_bounds\\.max\\[0\\]: the upper bound 1\\.0 of control 0 must be above its lower bound 2\\.0")
rejected_case(hion-train.control-bounds-all-null MAKE c.json FROM good.config.json
  SET [[problem.control_bounds={"min": [null], "max": [null]}]] RUN "${tr}"
  EXPECT "${trerr}problem\\.control_bounds: every bound is null; leave control_bounds out for an unbounded problem")
rejected_case(hion-train.control-bounds-length MAKE c.json FROM good.config.json
  SET [[problem.control_bounds={"min": [-1, -1], "max": [1, 1]}]] RUN "${tr}"
  EXPECT "${trerr}problem\\.control_bounds\\.min: expected 1 number or null \\(one per control of")
rejected_case(hion-train.absurd-width MAKE c.json FROM good.config.json
  SET state_network.width=1000000000 RUN "${tr}"
  EXPECT "${trerr}state_network\\.width: expected an integer in \\[2, 4096\\]; found 1000000000")
rejected_case(hion-train.absurd-parameter-count MAKE c.json FROM good.config.json
  SET costate_network.width=4096 costate_network.depth=64 costate_network.blocks=64 RUN "${tr}"
  EXPECT "${trerr}costate_network: width 4096, depth 64, blocks 64 give [0-9]+ parameters for double_integrator; at most 100000000 are supported")
rejected_case(hion-train.too-large-for-this-machine MAKE c.json FROM good.config.json
  SET state_network.width=1000 [=[schedule=[{"solver": "lm", "points": 10}]]=] RUN "${tr}"
  NORMALIZE "more than the [0-9.e+]+ [GM]B this process may use \\([a-z -]+\\)" "more than the M GB this process may use (its limit)"
  EXPECT "${trerr}schedule\\[0\\] \\(506026 parameters; a 10-point Jacobian and the 506026\\^2 normal matrix of Levenberg-Marquardt\\) needs about [0-9.e+]+ GB of memory, more than the [0-9.e+]+ [GM]B this process may use \\((physical memory|ulimit -v)\\)")
rejected_case(hion-train.empty-schedule MAKE c.json FROM good.config.json SET schedule=[] RUN "${tr}"
  EXPECT "${trerr}schedule: expected at least one stage; found none")
rejected_case(hion-train.unknown-solver MAKE c.json FROM good.config.json SET [[schedule.0.solver="adam"]]
  RUN "${tr}" EXPECT "${trerr}schedule\\[0\\]\\.solver: unknown solver \"adam\" \\(known: lbfgs, lm, lm_blas\\)")
rejected_case(hion-train.precision-without-lm-blas MAKE c.json FROM good.config.json
  SET [[schedule.0.precision="mixed"]] RUN "${tr}"
  EXPECT "${trerr}schedule\\[0\\]\\.precision: only the solver \"lm_blas\" takes a precision")
rejected_case(hion-train.unknown-precision MAKE c.json FROM good.config.json
  SET [[schedule.0.solver="lm_blas"]] [[schedule.0.precision="half"]] RUN "${tr}"
  EXPECT "${trerr}schedule\\[0\\]\\.precision: unknown precision \"half\" \\(known: double, mixed\\)")
rejected_case(hion-train.zero-bar MAKE c.json FROM good.config.json
  SET [=[bars={"terminal_error_median": 0}]=] RUN "${tr}"
  EXPECT "${trerr}bars\\.terminal_error_median: expected a number > 0; found 0")
rejected_case(hion-train.toward-rest-fraction-zero MAKE c.json FROM good.config.json
  SET [[schedule.0.toward_rest={"fraction": 0}]] RUN "${tr}"
  EXPECT "${trerr}schedule\\[0\\]\\.toward_rest\\.fraction: expected a number in \\(0, 1\\]; found 0")
rejected_case(hion-train.zero-points MAKE c.json FROM good.config.json SET schedule.0.points=0
  RUN "${tr}" EXPECT "${trerr}schedule\\[0\\]\\.points: expected an integer in \\[1, 10000000\\]; found 0")
rejected_case(hion-train.absurd-iterations MAKE c.json FROM good.config.json
  SET schedule.0.iterations=1000000000 RUN "${tr}"
  EXPECT "${trerr}schedule\\[0\\]\\.iterations: expected an integer in \\[1, 100000000\\]; found 1000000000")
rejected_case(hion-train.iterations-overflow MAKE c.json FROM good.config.json
  SET [=[schedule=[{"solver": "lbfgs", "rounds": 30, "iterations": 100000000, "points": 10}]]=] RUN "${tr}"
  EXPECT "${trerr}schedule: schedules more than 2147483647 iterations in all \\(rounds times iterations, summed over the stages\\), the most a checkpoint and the weights' provenance count")
rejected_case(hion-train.time-power-out-of-range MAKE c.json FROM good.config.json
  SET schedule.0.time_power=11 RUN "${tr}"
  EXPECT "${trerr}schedule\\[0\\]\\.time_power: expected a number in \\[1, 10\\]; found 11")
rejected_case(hion-train.diverges MAKE c.json FROM good.config.json
  SET [[problem.system="van_der_pol"]] [[problem.constants={"mu": 1e300}]] RUN "${tr} --quiet"
  EXPECT "^hion-train: error: training diverged \\(.*\\) at stage 1/1, round 1/1 \\(Ceres: .*\\); no weights written; no checkpoint was written$")
# --init and --resume
rejected_case(hion-train.snapshots-not-a-directory FILES good.config.json
  RUN "hion-train good.config.json -o out.json --snapshots good.config.json"
  INPUT "a file where the snapshot directory goes"
  EXPECT [=[^hion-train: error: --snapshots: good\.config\.json is not a directory and cannot be made one]=])
rejected_case(hion-train.init-missing FILES good.config.json
  RUN "hion-train good.config.json -o out.json --init missing.json"
  INPUT "no such file"
  EXPECT [=[^hion-train: error: missing\.json: cannot open: No such file or directory]=])
rejected_case(hion-train.init-is-a-config FILES good.config.json
  RUN "hion-train good.config.json -o out.json --init good.config.json"
  INPUT "the config given as the weights"
  EXPECT [=[^hion-train: error: good\.config\.json: format: expected "hion-weights"; found "hion-config"]=])
rejected_case(hion-train.init-other-system FILES good.config.json
  MAKE vdp.json FROM good.weights.json
  SET [[problem.system="van_der_pol"]] [[problem.constants={"mu": 1.0}]] problem.invariant=[false]
      [[provenance.config.problem.system="van_der_pol"]]
      [[provenance.config.problem.constants={"mu": 1.0}]] provenance.config.problem.invariant=[false]
  RUN "hion-train good.config.json -o out.json --init vdp.json"
  INPUT "`vdp.json`: `good.weights.json` made a Van der Pol model (the same sizes), to fine-tune for the double integrator"
  EXPECT [=[^hion-train: error: --init: weights are for system 'van_der_pol', the config trains 'double_integrator']=])
rejected_case(hion-train.init-other-architecture FILES good.weights.json
  MAKE c.json FROM good.config.json SET state_network.width=3
  RUN "hion-train c.json -o out.json --init good.weights.json"
  EXPECT [=[^hion-train: error: --init: the weights' state_network\.width is [0-9]+, the config's 3 \(fine-tuning keeps the architecture\)]=])
rejected_case(hion-train.init-truncated FILES good.config.json MAKE w.json FROM good.weights.json
  TRUNCATE 2000 RUN "hion-train good.config.json -o out.json --init w.json"
  EXPECT [=[^hion-train: error: w\.json: .*not valid JSON at byte 2001]=])
rejected_case(hion-train.resume-missing FILES good.config.json
  RUN "hion-train good.config.json -o out.json --resume missing.json"
  INPUT "no such file"
  EXPECT [=[^hion-train: error: missing\.json: cannot open: No such file or directory]=])
rejected_case(hion-train.resume-a-directory FILES good.config.json SETUP "mkdir d"
  RUN "hion-train good.config.json -o out.json --resume d" INPUT "a directory"
  EXPECT [=[^hion-train: error: d: is a directory]=])
rejected_case(hion-train.resume-weights-not-checkpoint FILES good.config.json good.weights.json
  RUN "hion-train good.config.json -o out.json --resume good.weights.json"
  INPUT "a weights file given as the checkpoint"
  EXPECT [=[^hion-train: error: good\.weights\.json: format: expected "hion-checkpoint"; found "hion-weights"]=])
rejected_case(hion-train.resume-truncated FILES good.config.json
  MAKE ck.json FROM good.checkpoint.json TRUNCATE 1000
  RUN "hion-train good.config.json -o out.json --resume ck.json"
  EXPECT [=[^hion-train: error: ck\.json: .*not valid JSON at byte 1001]=])
rejected_case(hion-train.resume-other-config FILES good.checkpoint.json
  MAKE c.json FROM good.config.json REPLACE [["seed": 1]] [["seed": 2]]
  RUN "hion-train c.json -o out.json --resume good.checkpoint.json"
  EXPECT [=[^hion-train: error: good\.checkpoint\.json: the checkpoint was made with a different config than c\.json]=])
rejected_case(hion-train.resume-round-beyond-stage FILES good.config.json
  MAKE ck.json FROM good.checkpoint.json SET state.round=5
  RUN "hion-train good.config.json -o out.json --resume ck.json"
  EXPECT [=[^hion-train: error: ck\.json: state\.round: expected a round in \[0, 0\] of stage 0; found 5]=])
rejected_case(hion-train.resume-params-count FILES good.config.json
  MAKE ck.json FROM good.checkpoint.json REMOVE params.0
  RUN "hion-train good.config.json -o out.json --resume ck.json"
  EXPECT [=[^hion-train: error: ck\.json: params: expected 40 numbers]=])
rejected_case(hion-train.resume-radius-zero FILES good.config.json
  MAKE ck.json FROM good.checkpoint.json SET state.trust_region_radius=0
  RUN "hion-train good.config.json -o out.json --resume ck.json"
  EXPECT [=[^hion-train: error: ck\.json: state\.trust_region_radius: expected a number > 0]=])
# Issue #27: a checkpoint's counters fit its schedule (the finished weights must be able to
# record them), and a checkpoint has no field this build does not write.
rejected_case(hion-train.resume-iterations-beyond-schedule FILES good.config.json
  MAKE ck.json FROM good.checkpoint.json SET state.iterations=2147483600
  RUN "hion-train good.config.json -o out.json --resume ck.json"
  EXPECT [=[^hion-train: error: ck\.json: state\.iterations: 2147483600 is more than the 0 the schedule runs before stage 0, round 0$]=])
rejected_case(hion-train.resume-unknown-field FILES good.config.json
  MAKE ck.json FROM good.checkpoint.json SET state.learning_rate=0.1
  RUN "hion-train good.config.json -o out.json --resume ck.json"
  EXPECT [=[^hion-train: error: ck\.json: state\.learning_rate: unknown field \(known: stage, round, trust_region_radius, iterations, seconds\)$]=])
rejected_case(hion-train.resume-unknown-top-level-field FILES good.config.json
  MAKE ck.json FROM good.checkpoint.json SET [[comment="resume me"]]
  RUN "hion-train good.config.json -o out.json --resume ck.json"
  EXPECT [=[^hion-train: error: ck\.json: comment: unknown field \(known: format, version, config, parent, state, params\)$]=])
# The checkpoint path holds something else: it would be replaced by the first checkpoint and
# deleted with the last. Left as it is (the harness checks the directory is unchanged).
rejected_case(hion-train.checkpoint-path-holds-another-file FILES good.config.json
  SETUP "echo 'my notes' > out.json.checkpoint" INPUT "`out.json.checkpoint` holding a line of text"
  RUN "hion-train good.config.json -o out.json"
  EXPECT [=[^hion-train: error: the checkpoint path out\.json\.checkpoint holds not a checkpoint \(out\.json\.checkpoint: .*\); it is left as it is: remove it, or give --checkpoint another path$]=])
rejected_case(hion-train.checkpoint-path-holds-a-link FILES good.config.json
  SETUP "ln -s elsewhere out.json.checkpoint" INPUT "`out.json.checkpoint` a symbolic link"
  RUN "hion-train good.config.json -o out.json"
  EXPECT [=[^hion-train: error: the checkpoint path out\.json\.checkpoint holds a symbolic link; it is left as it is]=])
rejected_case(hion-train.checkpoint-path-holds-another-config FILES good.config.json
  MAKE out.json.checkpoint FROM good.checkpoint.json SET config.seed=2
  RUN "hion-train good.config.json -o out.json"
  EXPECT [=[^hion-train: error: the checkpoint path out\.json\.checkpoint holds a checkpoint of another config; it is left as it is]=])
# Misuse of the command line and of the outputs.
rejected_case(hion-train.unknown-flag FILES good.config.json EXIT 2
  RUN "hion-train good.config.json -o out.json --seed 3"
  EXPECT [=[^hion-train: unknown option '--seed'$]=])
rejected_case(hion-train.missing-output-value FILES good.config.json EXIT 2
  RUN "hion-train good.config.json -o" EXPECT [=[^hion-train: -o needs a path$]=])
rejected_case(hion-train.no-output FILES good.config.json EXIT 2
  RUN "hion-train good.config.json" EXPECT [=[^hion-train: no output given \(-o OUT\.json\)$]=])
rejected_case(hion-train.no-config EXIT 2 RUN "hion-train -o out.json"
  EXPECT [=[^hion-train: no config given$]=])
rejected_case(hion-train.two-configs FILES good.config.json EXIT 2
  RUN "hion-train good.config.json good.config.json -o out.json"
  EXPECT [=[^hion-train: more than one config given]=])
rejected_case(hion-train.init-and-resume FILES good.config.json good.weights.json good.checkpoint.json EXIT 2
  RUN "hion-train good.config.json -o out.json --init good.weights.json --resume good.checkpoint.json"
  EXPECT [=[^hion-train: --init and --resume exclude each other]=])
rejected_case(hion-train.missing-config RUN "hion-train missing.json -o out.json"
  INPUT "no such file"
  EXPECT [=[^hion-train: error: missing\.json: cannot open: No such file or directory$]=])
rejected_case(hion-train.config-is-a-directory SETUP "mkdir d" RUN "hion-train d -o out.json"
  INPUT "a directory" EXPECT [=[^hion-train: error: d: is a directory$]=])
rejected_case(hion-train.output-is-the-config FILES good.config.json EXIT 2
  RUN "hion-train good.config.json -o ./good.config.json"
  EXPECT [=[^hion-train: -o \./good\.config\.json would overwrite the config good\.config\.json$]=])
rejected_case(hion-train.output-is-the-init-weights FILES good.config.json good.weights.json EXIT 2
  RUN "hion-train good.config.json -o good.weights.json --init good.weights.json"
  EXPECT [=[^hion-train: -o good\.weights\.json would overwrite the --init weights good\.weights\.json$]=])
rejected_case(hion-train.checkpoint-is-the-output FILES good.config.json EXIT 2
  RUN "hion-train good.config.json -o out.json --checkpoint out.json"
  EXPECT [=[^hion-train: -o and --checkpoint name the same file \(out\.json\)$]=])
rejected_case(hion-train.checkpoint-is-the-config FILES good.config.json EXIT 2
  RUN "hion-train good.config.json -o out.json --checkpoint good.config.json"
  EXPECT [=[^hion-train: the checkpoint good\.config\.json would overwrite the config good\.config\.json$]=])
rejected_case(hion-train.output-is-a-directory FILES good.config.json SETUP "mkdir out.json"
  RUN "hion-train good.config.json -o out.json"
  EXPECT [=[^hion-train: error: out\.json: is a directory$]=])
rejected_case(hion-train.output-is-a-fifo FILES good.config.json SETUP "mkfifo out.json"
  RUN "hion-train good.config.json -o out.json"
  EXPECT [=[^hion-train: error: out\.json: not a regular file]=])
rejected_case(hion-train.checkpoint-is-a-directory FILES good.config.json SETUP "mkdir ck"
  RUN "hion-train good.config.json -o out.json --checkpoint ck"
  EXPECT [=[^hion-train: error: ck: is a directory$]=])
rejected_case(hion-train.output-directory-missing FILES good.config.json
  RUN "hion-train good.config.json -o missing/out.json"
  EXPECT [=[^hion-train: error: missing/out\.json: cannot create a temporary file in missing/: No such file or directory$]=])
rejected_case(hion-train.output-in-proc FILES good.config.json
  RUN "hion-train good.config.json -o /proc/hion-rejected.json"
  EXPECT [=[^hion-train: error: /proc/hion-rejected\.json: cannot create a temporary file in /proc/]=])
rejected_case(hion-train.output-read-only FILES good.config.json SETUP "mkdir ro && chmod 555 ro"
  SKIP_IF_WRITABLE ro INPUT "`ro/` of mode 0555" RUN "hion-train good.config.json -o ro/out.json"
  EXPECT [=[^hion-train: error: ro/out\.json: cannot create a temporary file in ro/: Permission denied$]=])
rejected_case(hion-train.help EXIT 0 RUN "hion-train --help" INPUT "" EXPECT "")

# ---------------------------------------------------------------------------------------------
# hion-evaluate: weights file -> report

rejected_case(hion-evaluate.not-json FILES not-json.txt RUN "hion-evaluate not-json.txt"
  INPUT "a line of text"
  EXPECT [=[^hion-evaluate: error: not-json\.txt: \(top level\): not valid JSON at byte 1]=])
rejected_case(hion-evaluate.truncated MAKE w.json FROM good.weights.json TRUNCATE 3000
  RUN "hion-evaluate w.json" EXPECT [=[^hion-evaluate: error: w\.json: .*not valid JSON at byte 3001]=])
rejected_case(hion-evaluate.config-not-weights FILES good.config.json RUN "hion-evaluate good.config.json"
  INPUT "a training config"
  EXPECT [=[^hion-evaluate: error: good\.config\.json: format: expected "hion-weights"; found "hion-config"]=])
rejected_case(hion-evaluate.params-count MAKE w.json FROM good.weights.json
  REMOVE costate_generator.params.24 RUN "hion-evaluate w.json"
  EXPECT [=[^hion-evaluate: error: w\.json: costate_generator\.params: expected 25 numbers for width 2, depth 1, blocks 0; found 24]=])
rejected_case(hion-evaluate.provenance-tampered MAKE w.json FROM good.weights.json
  SET provenance.config.problem.cost.control_weight=[1] RUN "hion-evaluate w.json"
  EXPECT [=[^hion-evaluate: error: w\.json: provenance\.config\.problem\.cost\.control_weight\[0\]: is 1(\.0)? but problem\.cost\.control_weight\[0\] is 0\.5]=])
rejected_case(hion-evaluate.nul-after-document MAKE w.json FROM good.weights.json
  SETUP [[printf '\000' >> w.json]] INPUT "`good.weights.json`, then a NUL byte" RUN "hion-evaluate w.json"
  EXPECT [=[^hion-evaluate: error: w\.json: \(top level\): not valid JSON at byte 3165: a NUL byte]=])
rejected_case(hion-evaluate.horizon-near-zero MAKE w.json FROM good.weights.json
  SET problem.horizon=1e-12 provenance.config.problem.horizon=1e-12 RUN "hion-evaluate w.json"
  EXPECT [=[^hion-evaluate: error: w\.json: problem\.horizon: expected a number of seconds in \[0\.001, 10000\]]=])
rejected_case(hion-evaluate.missing-input RUN "hion-evaluate missing.json" INPUT "no such file"
  EXPECT [=[^hion-evaluate: error: missing\.json: cannot open: No such file or directory$]=])
rejected_case(hion-evaluate.input-is-a-directory SETUP "mkdir d" RUN "hion-evaluate d"
  INPUT "a directory" EXPECT [=[^hion-evaluate: error: d: is a directory$]=])
rejected_case(hion-evaluate.unknown-flag FILES good.weights.json EXIT 2
  RUN "hion-evaluate good.weights.json --sample 5"
  EXPECT [=[^hion-evaluate: unknown option or missing value: '--sample'$]=])
rejected_case(hion-evaluate.missing-value FILES good.weights.json EXIT 2
  RUN "hion-evaluate good.weights.json --samples"
  EXPECT [=[^hion-evaluate: unknown option or missing value: '--samples'$]=])
rejected_case(hion-evaluate.bad-count FILES good.weights.json EXIT 2
  RUN "hion-evaluate good.weights.json --samples 0"
  EXPECT [=[^hion-evaluate: bad value for --samples$]=])
rejected_case(hion-evaluate.no-input EXIT 2 RUN "hion-evaluate --samples 5"
  EXPECT [=[^hion-evaluate: no weights file given$]=])
rejected_case(hion-evaluate.json-is-the-input FILES good.weights.json EXIT 2
  RUN "hion-evaluate good.weights.json --json ./good.weights.json"
  EXPECT [=[^hion-evaluate: --json \./good\.weights\.json would overwrite the weights file good\.weights\.json$]=])
rejected_case(hion-evaluate.json-directory-missing FILES good.weights.json
  RUN "hion-evaluate good.weights.json --samples 2 --json missing/e.json"
  EXPECT [=[^hion-evaluate: error: missing/e\.json: cannot create a temporary file in missing/: No such file or directory$]=])
rejected_case(hion-evaluate.json-is-a-directory FILES good.weights.json SETUP "mkdir e.json"
  RUN "hion-evaluate good.weights.json --samples 2 --json e.json"
  EXPECT [=[^hion-evaluate: error: e\.json: is a directory$]=])
rejected_case(hion-evaluate.help EXIT 0 RUN "hion-evaluate --help" INPUT "" EXPECT "")

# ---------------------------------------------------------------------------------------------
# hion-sim: scenario file -> trajectories and metrics (an output directory)

set(sim "hion-sim s.json -o out")
set(simerr "^hion-sim: error: s\\.json: ")

rejected_case(hion-sim.scenario-too-large SETUP "truncate -s 5M s.json" RUN "${sim}"
  INPUT "a sparse file of 5 MiB"
  EXPECT "${simerr}is larger than 4 MiB, the most a scenario may be")
# 9e7 ticks of a 2-state plant: a ~26 GB trajectory, refused before any run (the estimate,
# kBytesPerRowValue, is measured; hion-sim keeps every run's rows until it writes them all).
rejected_case(hion-sim.trajectory-too-large FILES good.weights.json MAKE s.json FROM good.scenario.json
  SET duration=90000 [=[timing={"tick": 0.001, "plant_substeps": 1, "sampling_period": 0.5}]=] RUN "${sim}"
  NORMALIZE "more than the [0-9.e+]+ [GM]B this process may use \\([a-z -]+\\)" "more than the M GB this process may use (its limit)"
  EXPECT "^hion-sim: error: s\\.json: keeping the runs' trajectories until every output is written needs about 25\\.9 GB of memory, more than the [0-9.e+]+ [GM]B this process may use \\((physical memory|ulimit -v)\\)")
rejected_case(hion-sim.nmpc-too-large FILES good.weights.json MAKE s.json FROM good.scenario.json
  SET [=[controller={"kind": "ideal-nmpc", "cost_from": "good.weights.json", "intervals": 200000}]=]
  RUN "${sim}" NEEDS_MEMORY_LIMIT
  NORMALIZE "more than the [0-9.e+]+ [GM]B this process may use \\([a-z -]+\\)" "more than the M GB this process may use (its limit)"
  EXPECT "${simerr}controller\\.intervals: the transcription of 200000 intervals needs about 819 MB of memory, more than the [0-9.e+]+ [GM]B this process may use \\((physical memory|ulimit -v)\\)")
rejected_case(hion-sim.not-json FILES not-json.txt RUN "hion-sim not-json.txt -o out"
  INPUT "a line of text"
  EXPECT [=[^hion-sim: error: not-json\.txt: \(top level\): not valid JSON at byte 1]=])
rejected_case(hion-sim.truncated MAKE s.json FROM good.scenario.json TRUNCATE 200 RUN "${sim}"
  EXPECT "${simerr}.*not valid JSON at byte 201")
rejected_case(hion-sim.duplicate-key MAKE s.json FROM good.scenario.json
  REPLACE [["duration": 0.5,]] [["duration": 0.5, "duration": 1,]] RUN "${sim}"
  EXPECT "${simerr}duration: duplicate field")
rejected_case(hion-sim.nan-literal MAKE s.json FROM good.scenario.json
  REPLACE [["duration": 0.5,]] [["duration": NaN,]] RUN "${sim}"
  EXPECT "${simerr}duration: not valid JSON at byte [0-9]+")
rejected_case(hion-sim.weights-not-scenario MAKE s.json FROM good.weights.json RUN "${sim}"
  EXPECT "${simerr}format: ")
rejected_case(hion-sim.unsupported-version MAKE s.json FROM good.scenario.json SET version=2
  RUN "${sim}" EXPECT "${simerr}version: unsupported")
rejected_case(hion-sim.unknown-field MAKE s.json FROM good.scenario.json SET [[timming={}]]
  RUN "${sim}" EXPECT "${simerr}timming: unknown field")
rejected_case(hion-sim.missing-mode MAKE s.json FROM good.scenario.json REMOVE mode
  RUN "${sim}" EXPECT "${simerr}mode: required field is missing")
rejected_case(hion-sim.unknown-system MAKE s.json FROM good.scenario.json SET [[plant.system="pendulum"]]
  RUN "${sim}" EXPECT "${simerr}plant\\.system: unknown system")
rejected_case(hion-sim.initial-state-length MAKE s.json FROM good.scenario.json
  SET initial_state=[0,0,0] RUN "${sim}" EXPECT "${simerr}initial_state: expected 2 numbers")
rejected_case(hion-sim.weights-missing MAKE s.json FROM good.scenario.json
  SET [[controller.weights="missing.json"]] RUN "${sim} --repo ."
  EXPECT "${simerr}controller\\.weights: file not found: \"missing\\.json\" \\(tried missing\\.json, missing\\.json, /.*/missing\\.json\\)$"
  NORMALIZE ", /[^,]*/missing\\.json\\)" ", SOURCE_TREE/missing.json)")
rejected_case(hion-sim.weights-path-nul MAKE s.json FROM good.scenario.json FILES good.weights.json
  SET [[controller.weights="good.weights.json\u0000.other"]] RUN "${sim}"
  EXPECT "${simerr}controller\\.weights: a path with a NUL byte \\(byte 18\\) names no file$")
rejected_case(hion-sim.weights-invalid FILES not-json.txt MAKE s.json FROM good.scenario.json
  SET [[controller.weights="not-json.txt"]] RUN "${sim}"
  EXPECT "${simerr}controller\\.weights: not-json\\.txt: \\(top level\\): not valid JSON")
rejected_case(hion-sim.weights-other-system MAKE vdp.json FROM good.weights.json
  SET [[problem.system="van_der_pol"]] [[problem.constants={"mu": 1.0}]] problem.invariant=[false]
      [[provenance.config.problem.system="van_der_pol"]]
      [[provenance.config.problem.constants={"mu": 1.0}]] provenance.config.problem.invariant=[false]
  SETUP [[sed 's/good.weights.json/vdp.json/' good.scenario.json > s.json]] FILES good.scenario.json
  RUN "${sim}"
  INPUT "`good.scenario.json` naming `vdp.json`: `good.weights.json` made a Van der Pol model"
  EXPECT "${simerr}controller\\.weights: vdp\\.json is a controller for van_der_pol; the plant is double_integrator")
rejected_case(hion-sim.key-with-newline MAKE s.json FROM good.scenario.json
  REPLACE [["mode": "closed-loop",]] [["mo\nde": 1, "mode": "closed-loop",]] RUN "${sim}"
  EXPECT "${simerr}\"mo\\\\nde\": unknown field")
# Issue #14 classes 1 and 2: counts made of real input, checked where read (before, the first
# died of SIGFPE and the second ran for ever, both after `--check` called them valid).
rejected_case(hion-sim.sampling-period-absurd MAKE s.json FROM good.scenario.json
  SET timing.sampling_period=1e300 RUN "${sim}"
  EXPECT "${simerr}timing\\.sampling_period: longer than the duration \\(0\\.5 s\\); found 1e\\+?300")
rejected_case(hion-sim.tick-absurd MAKE s.json FROM good.scenario.json
  SET duration=1e30 [[timing={"tick": 1e29, "sampling_period": 1e29}]] RUN "${sim}"
  EXPECT "${simerr}duration: expected at most 1e6 s \\(bounds the time stamps and the work\\); found 1e\\+?30")
rejected_case(hion-sim.tick-longer-than-horizon MAKE s.json FROM good.scenario.json FILES good.weights.json
  SET duration=6 [[timing={"tick": 3, "sampling_period": 3}]] RUN "${sim}"
  EXPECT "${simerr}timing\\.tick: the tick \\(3\\.0 s\\) is longer than the horizon of controller\\.weights \\(2\\.0 s\\): each held command would outlast the plan")
rejected_case(hion-sim.plant-substeps-absurd MAKE s.json FROM good.scenario.json
  SET duration=100 [[timing={"tick": 1e-3, "plant_substeps": 100000, "sampling_period": 0.1}]] RUN "${sim}"
  EXPECT "${simerr}timing\\.plant_substeps: ticks × plant_substeps is 100000 × 100000; at most 1e9 plant steps")
rejected_case(hion-sim.weights-horizon-near-zero MAKE tiny.json FROM good.weights.json
  SET problem.horizon=1e-12 provenance.config.problem.horizon=1e-12
  SETUP [[sed 's/good.weights.json/tiny.json/' good.scenario.json > s.json]] FILES good.scenario.json
  RUN "${sim}" INPUT "`good.scenario.json` naming `tiny.json`: `good.weights.json` with a horizon of 1e-12 s"
  EXPECT "${simerr}controller\\.weights: tiny\\.json: problem\\.horizon: expected a number of seconds in \\[0\\.001, 10000\\]")
rejected_case(hion-sim.controller-horizon-near-zero MAKE s.json FROM good.scenario.json FILES good.weights.json
  SET [[controller={"kind": "ideal-nmpc", "cost_from": "good.weights.json", "horizon": 1e-12}]] RUN "${sim}"
  EXPECT "${simerr}controller\\.horizon: expected a number of seconds in \\[0\\.001, 10000\\]")
rejected_case(hion-sim.nmpc-intervals-absurd MAKE s.json FROM good.scenario.json FILES good.weights.json
  SET [[controller={"kind": "ideal-nmpc", "cost_from": "good.weights.json"}]]
      [[timing={"tick": 1e-8, "sampling_period": 0.1}]] RUN "${sim}"
  EXPECT "${simerr}controller\\.horizon: gives 200000000 intervals of one tick; at most 1e6")
rejected_case(hion-sim.slmpc-moves-absurd MAKE s.json FROM good.scenario.json FILES good.weights.json
  SET [[controller={"kind": "slmpc", "cost_from": "good.weights.json", "horizon": 10000}]]
      [[timing={"tick": 0.01, "sampling_period": 0.01}]] RUN "${sim}"
  EXPECT "${simerr}controller\\.horizon: gives 1000000 moves of the sampling period \\(0\\.01 s\\); expected 1 to 1000")
rejected_case(hion-sim.pinc-window-near-zero FILES good.scenario.json
  SETUP [=[sed 's/"window": 0.5$/"window": 1e-12/' "$HION_SOURCE_DIR/weights/pinc-vdp.json" > p.json && sed -e 's/"double_integrator"/"van_der_pol"/' -e 's/"kind": "hion", "weights": "good.weights.json"/"kind": "pinc", "model": "p.json"/' -e 's/"references": \[\[0.0, 1.0\]\]/"references": [[0.0, 1.0]], "cost": {"referenced": [0], "state_weight": [0, 1], "error_weight": [1], "control_weight": [0.5]}/' good.scenario.json > s.json]=]
  RUN "${sim}" INPUT "`good.scenario.json` running `weights/pinc-vdp.json` as PINC, its window 1e-12 s"
  EXPECT "${simerr}controller\\.model: p\\.json: window: expected a number of seconds in \\[0\\.0002, 2000\\]")
# Issue #14 class 8.
rejected_case(hion-sim.nul-after-document MAKE s.json FROM good.scenario.json FILES good.weights.json
  SETUP [[printf '\000garbage' >> s.json]] INPUT "`good.scenario.json`, then a NUL byte and `garbage`" RUN "${sim}"
  EXPECT "${simerr}\\(top level\\): not valid JSON at byte [0-9]+: a NUL byte .* after the document")
rejected_case(hion-sim.weights-nul-after-document MAKE w.json FROM good.weights.json
  SETUP [[printf '\000' >> w.json && sed 's/good.weights.json/w.json/' good.scenario.json > s.json]] FILES good.scenario.json
  RUN "${sim}" INPUT "`good.scenario.json` naming `w.json`: `good.weights.json`, then a NUL byte"
  EXPECT "${simerr}controller\\.weights: w\\.json: \\(top level\\): not valid JSON at byte 3165: a NUL byte")
rejected_case(hion-sim.missing-input RUN "hion-sim missing.json -o out" INPUT "no such file"
  EXPECT [=[^hion-sim: error: missing\.json: cannot open]=])
rejected_case(hion-sim.input-is-a-directory SETUP "mkdir d" RUN "hion-sim d -o out"
  INPUT "a directory" EXPECT [=[^hion-sim: error: d: is a directory$]=])
rejected_case(hion-sim.unknown-flag FILES good.scenario.json good.weights.json EXIT 2
  RUN "hion-sim good.scenario.json -o out --fast"
  EXPECT [=[^hion-sim: unknown option or missing value: '--fast'$]=])
rejected_case(hion-sim.no-output FILES good.scenario.json good.weights.json EXIT 2
  RUN "hion-sim good.scenario.json" EXPECT [=[^hion-sim: no output directory given \(-o OUTDIR\)$]=])
rejected_case(hion-sim.output-is-a-file FILES good.scenario.json good.weights.json
  RUN "hion-sim good.scenario.json -o good.weights.json"
  EXPECT [=[^hion-sim: error: good\.weights\.json: exists and is not a directory$]=])
rejected_case(hion-sim.output-under-a-file FILES good.scenario.json good.weights.json
  RUN "hion-sim good.scenario.json -o good.weights.json/out"
  EXPECT [=[^hion-sim: error: good\.weights\.json/out: cannot create the output directory: good\.weights\.json is not a directory$]=])
rejected_case(hion-sim.output-in-proc FILES good.scenario.json good.weights.json
  RUN "hion-sim good.scenario.json -o /proc/hion-rejected"
  EXPECT [=[^hion-sim: error: /proc/hion-rejected: cannot write in /proc: ]=])
rejected_case(hion-sim.output-read-only FILES good.scenario.json good.weights.json
  SETUP "mkdir ro && chmod 555 ro" SKIP_IF_WRITABLE ro INPUT "`ro/` of mode 0555" RUN "hion-sim good.scenario.json -o ro/out"
  EXPECT [=[^hion-sim: error: ro/out: cannot write in ro: Permission denied$]=])
# Issue #14 class 5: inputs never among the outputs; all outputs or none.
rejected_case(hion-sim.scenario-is-an-output FILES good.scenario.json good.weights.json EXIT 2
  SETUP "mkdir out && cp good.scenario.json out/metrics.json" INPUT "`good.scenario.json` as `out/metrics.json`"
  RUN "hion-sim out/metrics.json -o out --repo ."
  EXPECT [=[^hion-sim: -o out/metrics\.json would overwrite the scenario out/metrics\.json$]=])
rejected_case(hion-sim.weights-are-an-output FILES good.scenario.json good.weights.json EXIT 2
  SETUP [[mkdir out && cp good.weights.json out/trajectory.csv && sed 's#good.weights.json#out/trajectory.csv#' good.scenario.json > s.json]]
  INPUT "`good.scenario.json` naming `out/trajectory.csv`, a copy of `good.weights.json`" RUN "${sim}"
  EXPECT [=[^hion-sim: -o out/trajectory\.csv would overwrite the controller file out/trajectory\.csv$]=])
rejected_case(hion-sim.one-output-unwritable FILES good.scenario.json good.weights.json
  SETUP "mkdir -p out/metrics.json && echo old > out/trajectory.csv"
  INPUT "`out/metrics.json` a directory, `out/trajectory.csv` an old file" RUN "hion-sim good.scenario.json -o out"
  EXPECT [=[^hion-sim: error: out/metrics\.json: is a directory$]=])
rejected_case(hion-sim.help EXIT 0 RUN "hion-sim --help" INPUT "" EXPECT "")

# ---------------------------------------------------------------------------------------------
# hion-train-pinc: PINC config -> PINC weights

set(pinc "hion-train-pinc p.json -o out.json --quiet")
set(pincerr "^hion-train-pinc: error: p\\.json: ")

rejected_case(hion-train-pinc.not-json FILES not-json.txt RUN "hion-train-pinc not-json.txt -o out.json"
  INPUT "a line of text"
  EXPECT [=[^hion-train-pinc: error: not-json\.txt: \(top level\): not valid JSON at byte 1]=])
rejected_case(hion-train-pinc.hion-config-not-pinc MAKE p.json FROM good.config.json RUN "${pinc}"
  EXPECT "${pincerr}format: expected \"hion-pinc-config\"; found \"hion-config\"")
rejected_case(hion-train-pinc.unknown-system MAKE p.json FROM good.pinc-config.json
  SET [[system="cartpole"]] RUN "${pinc}" EXPECT "${pincerr}system: unknown system \"cartpole\"")
rejected_case(hion-train-pinc.absurd-width MAKE p.json FROM good.pinc-config.json
  SET network.width=1000000000 RUN "${pinc}"
  EXPECT "${pincerr}network\\.width: expected an integer in \\[2, 4096\\]; found 1000000000")
rejected_case(hion-train-pinc.domain-length MAKE p.json FROM good.pinc-config.json
  SET domain.state=[[-2,2]] RUN "${pinc}" EXPECT "${pincerr}domain\\.state: expected 2 intervals")
rejected_case(hion-train-pinc.window-near-zero MAKE p.json FROM good.pinc-config.json
  SET window=1e-12 RUN "${pinc}"
  EXPECT "${pincerr}window: expected a number of seconds in \\[0\\.0002, 2000\\] \\(5 windows are the MPC's horizon, 1 ms to 10\\^4 s\\); found 1e-12")
rejected_case(hion-train-pinc.nul-after-document MAKE p.json FROM good.pinc-config.json
  SETUP [[printf '\000' >> p.json]] INPUT "`good.pinc-config.json`, then a NUL byte" RUN "${pinc}"
  EXPECT "${pincerr}\\(top level\\): not valid JSON at byte [0-9]+: a NUL byte")
rejected_case(hion-train-pinc.missing-input RUN "hion-train-pinc missing.json -o out.json"
  INPUT "no such file"
  EXPECT [=[^hion-train-pinc: error: missing\.json: cannot open: No such file or directory$]=])
rejected_case(hion-train-pinc.input-is-a-directory SETUP "mkdir d" RUN "hion-train-pinc d -o out.json"
  INPUT "a directory" EXPECT [=[^hion-train-pinc: error: d: is a directory$]=])
rejected_case(hion-train-pinc.unknown-flag FILES good.pinc-config.json EXIT 2
  RUN "hion-train-pinc good.pinc-config.json -o out.json --held-out-samples 5"
  EXPECT [=[^hion-train-pinc: unknown option '--held-out-samples'$]=])
rejected_case(hion-train-pinc.missing-value FILES good.pinc-config.json EXIT 2
  RUN "hion-train-pinc good.pinc-config.json -o out.json --held-out"
  EXPECT [=[^hion-train-pinc: --held-out needs a count$]=])
rejected_case(hion-train-pinc.output-is-the-config FILES good.pinc-config.json EXIT 2
  RUN "hion-train-pinc good.pinc-config.json -o ./good.pinc-config.json"
  EXPECT [=[^hion-train-pinc: -o \./good\.pinc-config\.json would overwrite the config good\.pinc-config\.json$]=])
rejected_case(hion-train-pinc.output-is-a-directory FILES good.pinc-config.json SETUP "mkdir out.json"
  RUN "hion-train-pinc good.pinc-config.json -o out.json"
  EXPECT [=[^hion-train-pinc: error: out\.json: is a directory$]=])
rejected_case(hion-train-pinc.output-directory-missing FILES good.pinc-config.json
  RUN "hion-train-pinc good.pinc-config.json -o missing/out.json"
  EXPECT [=[^hion-train-pinc: error: missing/out\.json: cannot create a temporary file in missing/: No such file or directory$]=])
rejected_case(hion-train-pinc.help EXIT 0 RUN "hion-train-pinc --help" INPUT "" EXPECT "")
