; RUN: %opt -passes='print<shaderjit-deps>,print<shaderjit-caching>' \
; RUN:   -disable-output %s | FileCheck %s
; RUN: not %opt -passes='print<shaderjit-nope>' -disable-output %s 2>&1 \
; RUN:   | FileCheck --check-prefix=UNKNOWN %s

; The plugin registers the printers as function passes (opt wraps them in a
; function pass manager) and the analyses they need; an unknown name is
; refused. Without "shaderjit.dependent" arguments nothing is dependent.

; CHECK: Dependence for function 'plain' on {}:
; CHECK: independent  %A = fmul double %x, %p
; CHECK: Caching for function 'plain':
; UNKNOWN: unknown pass name 'print<shaderjit-nope>'

define double @plain(double %p, double "shaderjit.pixel" %x) {
entry:
  %A = fmul double %x, %p
  ret double %A
}
