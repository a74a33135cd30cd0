; A branch on %p ends the loop header; both arms re-enter it on separate back
; edges, so %p selects the header phi %A. Used by DependenceAnalysisTest,
; UniformityCrossCheckTest and SplitShaderRunTest.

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
