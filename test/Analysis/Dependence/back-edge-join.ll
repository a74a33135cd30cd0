; RUN: %opt -passes='print<shaderjit-deps>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s

; Rules 2 and 3: a branch on %p ends the loop header and both arms re-enter
; it on separate back edges, so the header is a join of that branch and %p
; selects the header phi %A; the exiting block %b is the branch's
; post-dominator, yet which iteration leaves depends on %p. (Once the header
; was no join and the loop not divergent: %R was cached with the value the
; loader computed after jumping from %header straight to %b.) Also read by
; UniformityCrossCheckTest and SplitShaderRunTest.

; CHECK: divergent loops: %header
; CHECK: header (controlled):
; CHECK: dependent %A = phi double {{.*}}
; CHECK: a (controlled):
; CHECK: b (controlled):
; CHECK: exit:
; CHECK-NEXT: dependent %R = phi double [ %A, %b ]

define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  br label %header
header:
  %i = phi i32 [ 0, %entry ], [ %i1, %a ], [ %i1, %b ]
  %A = phi double [ 0.0, %entry ], [ 1.0, %a ], [ %x, %b ]
  %i1 = add i32 %i, 1
  %fi = sitofp i32 %i to double
  %c = fcmp olt double %fi, %p
  br i1 %c, label %a, label %b
a:
  br label %header
b:
  %e = icmp slt i32 %i1, 4
  br i1 %e, label %header, label %exit
exit:
  %R = phi double [ %A, %b ]
  %S = fmul double %R, %p
  ret double %S
}
