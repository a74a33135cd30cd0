; RUN: %opt -passes='print<shaderjit-caching>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s

; Step 3: independent per-pixel operands the reader recomputes instead of
; loading (3c, speculation, is speculation.ll).

; a) Not a scalar number: the dependent select of two colours keeps the
; return from splitting into components, so the reader computes both
; aggregates (and writes all three channels); the double %B they take is
; cached.
; CHECK-LABEL: Caching for function 'aggregate':
; CHECK-NEXT: reader channels: r g b
; CHECK-NEXT: entry:
; CHECK-NEXT: cache %B = fmul double %x, %x
; CHECK-NEXT: dynamic R %A = insertvalue { double, double, double } poison, double %B, 0  ; recomputed: not a scalar number
define { double, double, double } @aggregate(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %B = fmul double %x, %x
  %A = insertvalue { double, double, double } poison, double %B, 0
  %C = insertvalue { double, double, double } %A, double %x, 1
  %c = fcmp ogt double %p, 0.0
  %D = select i1 %c, { double, double, double } %A, { double, double, double } %C
  ret { double, double, double } %D
}

; b) A cast of an input: the reader reads %i as cheaply as a slot.
; CHECK-LABEL: Caching for function 'input_cast':
; CHECK: dynamic R %A = sitofp i32 %i to double  ; recomputed: a cast of an input the reader reads as cheaply
; CHECK-NOT: cache {{.*}}
; CHECK: dynamic R ret double %B
define double @input_cast(double "shaderjit.dependent" %p, i32 "shaderjit.pixel" %i, double %u) {
entry:
  %A = sitofp i32 %i to double
  %B = fmul double %A, %p
  ret double %B
}

; d) %A changes every iteration of an independent loop whose body the
; reader needs (the accumulation depends on %p): one slot cannot hold it.
; The counter is uniform, and the reader runs the loop.
; CHECK-LABEL: Caching for function 'loop_varying':
; CHECK: loop:
; CHECK-NEXT: uniform R %i = phi i32 [ 0, %entry ], [ %i1, %loop ]
; CHECK: dynamic R %A = fmul double %xi, %x  ; recomputed: varies across iterations of a loop
; CHECK: uniform R br i1 %cmp, label %loop, label %exit
; CHECK-NOT: cache {{.*}}
; CHECK: dynamic R ret double %R
define double @loop_varying(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  br label %loop
loop:
  %i = phi i32 [ 0, %entry ], [ %i1, %loop ]
  %acc = phi double [ 0.0, %entry ], [ %B, %loop ]
  %xi = phi double [ %x, %entry ], [ %A, %loop ]
  %A = fmul double %xi, %x
  %t = fmul double %A, %p
  %B = fadd double %acc, %t
  %i1 = add i32 %i, 1
  %cmp = icmp slt i32 %i1, 4
  br i1 %cmp, label %loop, label %exit
exit:
  %R = phi double [ %B, %loop ]
  ret double %R
}
