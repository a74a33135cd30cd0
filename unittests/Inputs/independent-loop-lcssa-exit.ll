; A loop of constant trip count whose result leaves through the LCSSA phi %A.
; Used by DependenceAnalysisTest.IndependentLoopIsNotDivergent and
; CachingAnalysisTest.IndependentLoopResultIsCached.

define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  br label %loop
loop:
  %i = phi i32 [ 0, %entry ], [ %i1, %loop ]
  %acc = phi double [ %x, %entry ], [ %B, %loop ]
  %B = fmul double %acc, %x
  %i1 = add i32 %i, 1
  %cmp = icmp slt i32 %i1, 4
  br i1 %cmp, label %loop, label %exit
exit:
  %A = phi double [ %B, %loop ]
  %C = fmul double %A, %p
  ret double %C
}
