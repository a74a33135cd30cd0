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
