; RUN: %opt -passes='print<shaderjit-caching>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s

; Step 5: a cached value the reader can recompute in a few cheap operations
; from what it has anyway gives up its slot.

; Phong's colour: three channels, each one multiplication of the same
; varying %s by a uniform. One slot for %s instead of three.
; CHECK-LABEL: Caching for function 'shared_operand':
; CHECK-NEXT: reader channels: r g b
; CHECK-NEXT: entry:
; CHECK-NEXT: cache %s = fmul double %x, %x
; CHECK-NEXT: dynamic R %r = fmul double %s, %u  ; recomputed: recomputed from a cached operand
; CHECK-NEXT: dynamic R %g = fmul double %s, %v  ; recomputed: recomputed from a cached operand
; CHECK-NEXT: dynamic R %b = fmul double %s, %w  ; recomputed: recomputed from a cached operand
define { double, double, double } @shared_operand(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u, double %v, double %w) {
entry:
  %s = fmul double %x, %x
  %r = fmul double %s, %u
  %g = fmul double %s, %v
  %b = fmul double %s, %w
  %R = fmul double %r, %p
  %G = fmul double %g, %p
  %B = fmul double %b, %p
  %c0 = insertvalue { double, double, double } poison, double %R, 0
  %c1 = insertvalue { double, double, double } %c0, double %G, 1
  %c2 = insertvalue { double, double, double } %c1, double %B, 2
  ret { double, double, double } %c2
}

; Step 5 counts bytes, not values: two comparisons of the varying %d (Phong
; pow's base tested for > 0 and == 1) stay cached as two one-byte booleans,
; 2 bytes instead of the 8 of %d.
; CHECK-LABEL: Caching for function 'two_comparisons':
; CHECK-NEXT: reader channels: r
; CHECK-NEXT: entry:
; CHECK-NEXT: static %d = fmul double %x, %x
; CHECK-NEXT: cache %gt = fcmp ogt double %d, 0.000000e+00
; CHECK-NEXT: cache %one = fcmp oeq double %d, 1.000000e+00
define double @two_comparisons(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x) {
entry:
  %d = fmul double %x, %x
  %gt = fcmp ogt double %d, 0.0
  %one = fcmp oeq double %d, 1.0
  %a = select i1 %gt, double %p, double 0.0
  %b = select i1 %one, double 1.0, double %a
  ret double %b
}

; ... and a single value larger than its operand gives up its slot for it:
; the reader selects between the constants on the cached byte of %c.
; CHECK-LABEL: Caching for function 'select_on_a_boolean':
; CHECK-NEXT: reader channels: r
; CHECK-NEXT: entry:
; CHECK-NEXT: static %y = fmul double %x, %x
; CHECK-NEXT: cache %c = fcmp olt double %y, 5.000000e-01
; CHECK-NEXT: dynamic R %s = select i1 %c, double 2.000000e+00, double 3.000000e+00  ; recomputed: recomputed from a cached operand
define double @select_on_a_boolean(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x) {
entry:
  %y = fmul double %x, %x
  %c = fcmp olt double %y, 0.5
  %s = select i1 %c, double 2.0, double 3.0
  %r = fmul double %s, %p
  ret double %r
}

; %c is two operations on %a and %b, which the reader loads anyway.
; CHECK-LABEL: Caching for function 'from_cached_operands':
; CHECK-NEXT: reader channels: r
; CHECK-NEXT: entry:
; CHECK-NEXT: cache %a = fmul double %x, %x
; CHECK-NEXT: cache %b = fmul double %y, %y
; CHECK-NEXT: dynamic R %m = fmul double %a, %b  ; recomputed: recomputed from cached operands
; CHECK-NEXT: dynamic R %c = fadd double %m, %a  ; recomputed: recomputed from cached operands
define double @from_cached_operands(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double "shaderjit.pixel" %y) {
entry:
  %a = fmul double %x, %x
  %b = fmul double %y, %y
  %m = fmul double %a, %b
  %c = fadd double %m, %a
  %A = fmul double %a, %p
  %B = fmul double %b, %p
  %C = fmul double %c, %p
  %s = fadd double %A, %B
  %t = fadd double %s, %C
  ret double %t
}

; A division is not cheap: %q keeps its slot.
; CHECK-LABEL: Caching for function 'division':
; CHECK: cache %a = fmul double %x, %x
; CHECK-NEXT: cache %q = fdiv double %a, %u
define double @division(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %a = fmul double %x, %x
  %q = fdiv double %a, %u
  %A = fmul double %a, %p
  %Q = fmul double %q, %p
  %s = fadd double %A, %Q
  ret double %s
}
