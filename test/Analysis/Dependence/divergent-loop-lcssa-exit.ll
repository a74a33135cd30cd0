; RUN: %opt -passes='print<shaderjit-deps>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s

; Rule 3 in LCSSA form, as canonical modules are: the value leaves the
; divergent loop through the exit phi %A, whose incoming block is inside the
; loop but which is itself outside it. The user's block decides, so %A is
; dependent. (Once it was not, and the loader cached the value of a single
; iteration.) Also read by UniformityCrossCheckTest.

; CHECK: divergent loops: %loop
; CHECK: exit:
; CHECK-NEXT: dependent %A = phi double [ %B, %loop ]
; CHECK-NEXT: dependent %C = fadd double %A, 1.000000e+00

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
  %A = phi double [ %B, %loop ]
  %C = fadd double %A, 1.0
  ret double %C
}
