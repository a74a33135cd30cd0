; RUN: %opt -passes=shaderjit-split -S %s | FileCheck %s

; The loader and reader of SplitShader.cpp on an independent branch with a
; cached value in each arm (sharing a plane), a cached condition, a value
; speculated out of a dependent branch, a uniform value and a static one.
; Also read by SplitShaderRunTest.BranchesBitExact.

; Loader: the whole function (it shades the first frame), plus one store
; per cached value where it is defined, and for a speculated one at the end
; of its anchor; its only loads read the plane table.
; CHECK-LABEL: define internal double @test.loader(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u, ptr %planes, i64 %pixel) {
; CHECK-NEXT: entry:
; CHECK-NEXT: %U = fmul double %u, %u
; CHECK-NEXT: %c = fcmp ogt double %x, 0.000000e+00
; CHECK-NEXT: [[C8:%.*]] = zext i1 %c to i8
; CHECK-NEXT: [[T:%.*]] = getelementptr inbounds ptr, ptr %planes, i64 [[PC:[0-9]+]]
; CHECK-NEXT: [[P:%.*]] = load ptr, ptr [[T]]
; CHECK-NEXT: [[E:%.*]] = getelementptr inbounds i8, ptr [[P]], i64 %pixel
; CHECK-NEXT: store i8 [[C8]], ptr [[E]]
; CHECK-NEXT: br i1 %c, label %left, label %right
; CHECK: left:
; CHECK-NEXT: %A = call double @llvm.sqrt.f64(double %x)
; CHECK-NEXT: [[T:%.*]] = getelementptr inbounds ptr, ptr %planes, i64 [[PA:[0-9]+]]
; CHECK-NEXT: [[P:%.*]] = load ptr, ptr [[T]]
; CHECK-NEXT: [[E:%.*]] = getelementptr inbounds double, ptr [[P]], i64 %pixel
; CHECK-NEXT: store double %A, ptr [[E]]
; CHECK: right:
; CHECK-NEXT: %B = fmul double %x, %x
; CHECK-NEXT: %B1 = fadd double %B, %U
; The two arms never both run: one plane.
; CHECK-NEXT: [[T:%.*]] = getelementptr inbounds ptr, ptr %planes, i64 [[PA]]
; CHECK-NEXT: [[P:%.*]] = load ptr, ptr [[T]]
; CHECK-NEXT: [[E:%.*]] = getelementptr inbounds double, ptr [[P]], i64 %pixel
; CHECK-NEXT: store double %B1, ptr [[E]]
; CHECK: mid:
; CHECK: %d = fcmp olt double %p, 1.000000e+00
; CHECK-NEXT: %S.spec = fadd double %x, 3.000000e+00
; CHECK-NEXT: %S1.spec = fmul double %S.spec, %S.spec
; CHECK-NEXT: [[T:%.*]] = getelementptr inbounds ptr, ptr %planes, i64 [[PS:[0-9]+]]
; CHECK-NEXT: [[P:%.*]] = load ptr, ptr [[T]]
; CHECK-NEXT: [[E:%.*]] = getelementptr inbounds double, ptr [[P]], i64 %pixel
; CHECK-NEXT: store double %S1.spec, ptr [[E]]
; The dependent branch stays, with its own %S1: the loader computes the
; colour.
; CHECK-NEXT: br i1 %d, label %dep, label %exit
; CHECK: dep:
; CHECK-NEXT: %S = fadd double %x, 3.000000e+00
; CHECK-NEXT: %S1 = fmul double %S, %S
; CHECK-NOT: {{store|load double}}
; CHECK: ret double %R2
; CHECK-NEXT: }

; Reader: the cached values are loads from the same planes where they were
; defined, the condition a byte truncated back to i1; no static code (%B,
; %S), no store; the uniform %U is recomputed.
; CHECK-LABEL: define internal double @test.reader(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u, ptr %planes, i64 %pixel) {
; CHECK-NEXT: entry:
; CHECK-NEXT: %U = fmul double %u, %u
; CHECK-NEXT: [[T:%.*]] = getelementptr inbounds ptr, ptr %planes, i64 [[PC]]
; CHECK-NEXT: [[P:%.*]] = load ptr, ptr [[T]]
; CHECK-NEXT: [[E:%.*]] = getelementptr inbounds i8, ptr [[P]], i64 %pixel
; CHECK-NEXT: %c.cached = load i8, ptr [[E]]
; CHECK-NEXT: [[C:%.*]] = trunc i8 %c.cached to i1
; CHECK-NEXT: br i1 [[C]], label %left, label %right
; CHECK: left:
; CHECK-NEXT: [[T:%.*]] = getelementptr inbounds ptr, ptr %planes, i64 [[PA]]
; CHECK: %A.cached = load double
; CHECK-NEXT: %A2 = fmul double %A.cached, %p
; CHECK: right:
; CHECK-NEXT: [[T:%.*]] = getelementptr inbounds ptr, ptr %planes, i64 [[PA]]
; CHECK: %B1.cached = load double
; CHECK-NEXT: %B2 = call double @llvm.pow.f64(double %B1.cached, double %p)
; CHECK: mid:
; CHECK: br i1 %d, label %dep, label %exit
; CHECK: dep:
; CHECK-NEXT: [[T:%.*]] = getelementptr inbounds ptr, ptr %planes, i64 [[PS]]
; CHECK: %S1.cached = load double
; CHECK-NEXT: %S2 = fmul double %S1.cached, %m
; CHECK-NOT: store
; CHECK: ret double %R2
; CHECK-NEXT: }

declare double @llvm.pow.f64(double, double)
declare double @llvm.sqrt.f64(double)
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %U = fmul double %u, %u
  %c = fcmp ogt double %x, 0.0
  br i1 %c, label %left, label %right
left:
  %A = call double @llvm.sqrt.f64(double %x)
  %A2 = fmul double %A, %p
  br label %mid
right:
  %B = fmul double %x, %x
  %B1 = fadd double %B, %U
  %B2 = call double @llvm.pow.f64(double %B1, double %p)
  br label %mid
mid:
  %m = phi double [ %A2, %left ], [ %B2, %right ]
  %d = fcmp olt double %p, 1.0
  br i1 %d, label %dep, label %exit
dep:
  %S = fadd double %x, 3.0
  %S1 = fmul double %S, %S
  %S2 = fmul double %S1, %m
  br label %exit
exit:
  %R = phi double [ %S2, %dep ], [ %m, %mid ]
  %R2 = fadd double %R, %U
  ret double %R2
}
