; divergent-loop-plain-use.ll in LCSSA form: the value leaves through %A.
; Used by DependenceAnalysisTest.LcssaPhiLeavingDivergentLoopIsDependent and
; UniformityCrossCheckTest.DivergentLoopLcssaExit.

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
