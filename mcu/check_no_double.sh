#!/bin/sh
# Fails (exit 1) if ELF links any double-precision code: the soft-float
# double helpers from libgcc (the M4F FPU is single precision only, so every
# double op lands in one of these) or a double libm entry point (sin rather
# than sinf). Prints the offending symbols.
# Usage: check_no_double.sh firmware.elf
set -eu
elf=${1:?usage: check_no_double.sh ELF}
nm=${NM:-arm-none-eabi-nm}
[ -f "$elf" ] || { echo "check_no_double: no such file: $elf" >&2; exit 2; }

# Defined and undefined function symbols both count: either way it is used.
syms=$("$nm" "$elf" | awk '{ print $NF }' | sort -u) || exit 2

# libgcc's double soft-float ABI (RTABI names and the generic ones).
helpers='^(__aeabi_c?d[a-z0-9]+|__aeabi_(f|i|ui|l|ul)2d|__(add|sub|mul|div)df3|__negdf2|__(eq|ne|lt|le|gt|ge|un|c)df2|__extendsfdf2|__truncdfsf2|__float(un)?(si|di)df|__fix(uns)?df(si|di))$'
# Exact double libm names (erf is double, erff float, so no suffix rules),
# also in newlib's internal __ieee754_ spelling.
base='acos|asin|atan|atan2|cos|sin|tan|sincos|cosh|sinh|tanh|acosh|asinh|atanh|exp|exp2|expm1|log|log2|log10|log1p|pow|sqrt|cbrt|hypot|fabs|floor|ceil|round|lround|trunc|fmod|remainder|copysign|fmin|fmax|fma|ldexp|frexp|modf|scalbn|nan|erf|erfc|lgamma|tgamma|rem_pio2'
libm="^((__ieee754_)?($base)|__kernel_(sin|cos|tan|rem_pio2|standard))\$"

bad=$(printf '%s\n' "$syms" | grep -E -e "$helpers" -e "$libm" || true)
if [ -n "$bad" ]; then
    echo "check_no_double: FAIL: $elf links double-precision symbols:"
    printf '  %s\n' $bad
    exit 1
fi
echo "check_no_double: OK: $elf"
