; RUN: %opt -passes='print<shaderjit-deps>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s

; Rule 3: a loop whose trip count depends on %p is divergent; a plain
; (non-LCSSA) use of its accumulator after it is dependent, although no
; iteration's value depends on %p. Rule 4: its blocks are controlled. Also
; read by UniformityCrossCheckTest.

; CHECK: divergent loops: %loop
; CHECK: entry:
; CHECK: loop (controlled):
; CHECK-NEXT: independent %i = phi {{.*}}
; CHECK-NEXT: independent %acc = phi {{.*}}
; CHECK-NEXT: independent %B = fmul double %acc, %x
; CHECK-NEXT: independent %i1 = add i32 %i, 1
; CHECK-NEXT: dependent %cmp = icmp slt i32 %i1, %n
; CHECK: exit:
; CHECK-NEXT: dependent %A = fadd double %B, 1.000000e+00

define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %n = fptosi double %p to i32
  br label %loop
loop:
  %i = phi i32 [ 0, %entry ], [ %i1, %loop ]
  %acc = phi double [ %x, %entry ], [ %B, %loop ]
  %B = fmul double %acc, %x
  %i1 = add i32 %i, 1
  %cmp = icmp slt i32 %i1, %n
  br i1 %cmp, label %loop, label %exit
exit:
  %A = fadd double %B, 1.0
  ret double %A
}
