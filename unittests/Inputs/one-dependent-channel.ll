; The returned colour's green alone depends on %p: red is a cached product,
; blue a per-pixel input.
; Used by CachingAnalysisTest.OnlyDependentColourComponentsAreReaderLive and
; SplitShaderTest.ReaderReturnsOnlyTheDependentComponents.
define { double, double, double } @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %B = fmul double %x, %x
  %G = fmul double %B, %p
  %A = insertvalue { double, double, double } poison, double %B, 0
  %C = insertvalue { double, double, double } %A, double %G, 1
  %D = insertvalue { double, double, double } %C, double %x, 2
  ret { double, double, double } %D
}
