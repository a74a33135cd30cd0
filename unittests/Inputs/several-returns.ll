; Two returns, one per arm of a pixel branch, which splitShader refuses.
; Used by SplitShaderTest.SeveralReturnsAreAnError and
; SplitShaderTest.FailedSplitLeavesNoFunctionsBehind.

define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %x, 0.0
  br i1 %c, label %a, label %b
a:
  %A = fmul double %x, %p
  ret double %A
b:
  ret double %p
}
