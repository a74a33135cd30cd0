; A loop whose trip count depends on %p. The use after the loop is a plain
; (non-LCSSA) use of the accumulator. Used by DependenceAnalysisTest and
; UniformityCrossCheckTest.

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
