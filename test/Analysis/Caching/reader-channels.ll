; RUN: %opt -passes='print<shaderjit-caching>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s

; Step 1: only the components of the returned colour that depend on P seed
; the reader; the others keep what the loader wrote.

; Green alone depends on %p: red (%B) and blue (%x) are the loader's, and
; the insertvalues are not reader-live (no R), though %C and %D depend on
; %p. %B is cached for %G, not for red.
; CHECK-LABEL: Caching for function 'green':
; CHECK-NEXT: reader channels: g
; CHECK-NEXT: entry:
; CHECK-NEXT: cache %B = fmul double %x, %x
; CHECK-NEXT: dynamic R %G = fmul double %B, %p
; CHECK-NEXT: static %A = insertvalue {{.*}}
; CHECK-NEXT: dynamic %C = insertvalue {{.*}}
; CHECK-NEXT: dynamic %D = insertvalue {{.*}}
define { double, double, double } @green(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %B = fmul double %x, %x
  %G = fmul double %B, %p
  %A = insertvalue { double, double, double } poison, double %B, 0
  %C = insertvalue { double, double, double } %A, double %G, 1
  %D = insertvalue { double, double, double } %C, double %x, 2
  ret { double, double, double } %D
}

; A colour independent of %p needs no reader work: nothing is cached.
; CHECK-LABEL: Caching for function 'none':
; CHECK-NEXT: reader channels: none
; CHECK-NEXT: entry:
; CHECK-NEXT: static %B = fmul double %x, %u
define { double, double, double } @none(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %B = fmul double %x, %u
  %A = insertvalue { double, double, double } { double 0.0, double 0.0, double 1.0 }, double %B, 0
  ret { double, double, double } %A
}
