; RUN: %opt -passes=shaderjit-split -S %s | FileCheck %s

; An independent loop whose result the reader needs only after it runs in
; the loader alone: its LCSSA exit phi %A is cached, and the reader keeps
; none of the loop's values (its blocks are empty jumps, for later passes to
; fold). Also read by SplitShaderRunTest.IndependentLoopBitExact.

; CHECK-LABEL: define internal double @test.loader(
; CHECK: loop:
; CHECK: br i1 %cmp, label %loop, label %exit
; CHECK: exit:
; CHECK-NEXT: %A = phi double [ %B1, %loop ]
; CHECK: store double %A,

; CHECK-LABEL: define internal double @test.reader(
; CHECK-NEXT: entry:
; CHECK-NEXT: br label %loop
; CHECK: loop:
; CHECK-NEXT: br label %exit
; CHECK: exit:
; CHECK-NOT: phi
; CHECK: %A.cached = load double
; CHECK-NEXT: %C = fmul double %A.cached, %p
; CHECK-NEXT: ret double %C

define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  br label %loop
loop:
  %i = phi i32 [ 0, %entry ], [ %i1, %loop ]
  %acc = phi double [ %x, %entry ], [ %B, %loop ]
  %B = fmul double %acc, 1.25
  %B1 = fadd double %B, %x
  %i1 = add i32 %i, 1
  %cmp = icmp slt i32 %i1, 5
  br i1 %cmp, label %loop, label %exit
exit:
  %A = phi double [ %B1, %loop ]
  %C = fmul double %A, %p
  ret double %C
}
