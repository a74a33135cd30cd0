; RUN: %opt -passes='print<shaderjit-deps>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s

; Rule 3's other two ways for a loop to be divergent when no exit test
; depends on P.

; Both exiting blocks lie in the region of the dependent branch in the
; loop: which exit test runs depends on %p. The header is a join of its own
; dependent branch (both arms come back to it), so its counter phi selects
; by the branch, as in LLVM's UniformityInfo.
; CHECK-LABEL: Dependence for function 'exit_in_region' on {%p}:
; CHECK-NEXT: divergent loops: %header
; CHECK: header (controlled):
; CHECK-NEXT: dependent %i = phi {{.*}}
; CHECK-NEXT: dependent %i1 = add i32 %i, 1
; CHECK: a (controlled):
; CHECK-NEXT: dependent %e = icmp slt i32 %i1, 8
; CHECK: b (controlled):
; CHECK: exit:
; CHECK-NEXT: dependent %A = add i32 %i1, 0
define double @exit_in_region(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  br label %header
header:
  %i = phi i32 [ 0, %entry ], [ %i1, %a ], [ %i1, %b ]
  %i1 = add i32 %i, 1
  %c = fcmp ogt double %p, %x
  br i1 %c, label %a, label %b
a:
  %e = icmp slt i32 %i1, 8
  br i1 %e, label %header, label %exit
b:
  %f = icmp slt i32 %i1, 6
  br i1 %f, label %header, label %exit
exit:
  %A = add i32 %i1, 0
  %R = sitofp i32 %A to double
  ret double %R
}

; The only exit, %latch, post-dominates the dependent branch in %header and
; its test is independent, but the branch's %skip arm goes round again
; without passing it: whether an iteration reaches the exit test depends on
; %p. A value leaving the loop is then dependent.
; CHECK-LABEL: Dependence for function 'skip_to_header' on {%p}:
; CHECK-NEXT: divergent loops: %header
; CHECK: header (controlled):
; CHECK: skip (controlled):
; CHECK: latch (controlled):
; CHECK-NEXT: independent %t = fmul double %x, %x
; CHECK-NEXT: independent %e = fcmp olt double %t, %u
; CHECK: exit:
; CHECK-NEXT: dependent %R = phi double [ %t, %latch ]
define double @skip_to_header(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  br label %header
header:
  %s = fcmp ogt double %p, %u
  br i1 %s, label %skip, label %latch
skip:
  br label %header
latch:
  %t = fmul double %x, %x
  %e = fcmp olt double %t, %u
  br i1 %e, label %header, label %exit
exit:
  %R = phi double [ %t, %latch ]
  ret double %R
}
