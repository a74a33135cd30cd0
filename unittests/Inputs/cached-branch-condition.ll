; A branch on the pixel-only i1 %A whose arm and join depend on %p.
; Used by CachingAnalysisTest.BranchConditionTheReaderNeedsIsCached and
; CacheLayoutTest.BooleanTakesOneByte.

define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = fcmp ogt double %x, 0.0
  br i1 %A, label %then, label %join
then:
  %B = fmul double %p, 2.0
  br label %join
join:
  %C = phi double [ %B, %then ], [ %p, %entry ]
  ret double %C
}
