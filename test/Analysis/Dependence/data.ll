; RUN: %opt -passes='print<shaderjit-deps>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s

; Rule 1: an instruction is dependent if an operand is; pure intrinsics
; depend on their operands only; a load from a constant table depends on its
; address; any other call or load is dependent.

; CHECK-LABEL: Dependence for function 'operands' on {%p}:
; CHECK-NEXT: divergent loops: none
; CHECK-NEXT: entry:
; CHECK-NEXT: independent %B = fadd double %x, %u
; CHECK-NEXT: dependent %A = fmul double %B, %p
; CHECK-NEXT: dependent %C = fadd double %A, 1.000000e+00
define double @operands(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %B = fadd double %x, %u
  %A = fmul double %B, %p
  %C = fadd double %A, 1.0
  ret double %C
}

; CHECK-LABEL: Dependence for function 'pure_calls' on {%p}:
; CHECK: independent %A = call double @llvm.pow.f64(double %x, double %u)
; CHECK-NEXT: dependent %B = call double @llvm.sqrt.f64(double %p)
; CHECK-NEXT: independent %C = call double @llvm.sqrt.f64(double %A)
; CHECK-NEXT: dependent %D = fadd double %B, %C
declare double @llvm.pow.f64(double, double)
declare double @llvm.sqrt.f64(double)
define double @pure_calls(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = call double @llvm.pow.f64(double %x, double %u)
  %B = call double @llvm.sqrt.f64(double %p)
  %C = call double @llvm.sqrt.f64(double %A)
  %D = fadd double %B, %C
  ret double %D
}

; CHECK-LABEL: Dependence for function 'unknown_call' on {%p}:
; CHECK: dependent %A = call double @external(double %x)
; CHECK-NEXT: dependent %B = fadd double %A, %x
declare double @external(double)
define double @unknown_call(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = call double @external(double %x)
  %B = fadd double %A, %x
  ret double %B
}

; CHECK-LABEL: Dependence for function 'tables' on {%p}:
; CHECK: independent %A = load double, ptr %gx, align 8
; CHECK: dependent %B = load double, ptr %gp, align 8
; CHECK: dependent %C = load double, ptr %gm, align 8
@table = internal constant [4 x double]
    [double 1.0, double 2.0, double 3.0, double 4.0]
@mutable = internal global [4 x double] zeroinitializer
define double @tables(double "shaderjit.dependent" %p, i32 "shaderjit.pixel" %k, double %u) {
entry:
  %kk = and i32 %k, 3
  %gx = getelementptr inbounds [4 x double], ptr @table, i32 0, i32 %kk
  %A = load double, ptr %gx
  %pk = fptosi double %p to i32
  %pkk = and i32 %pk, 3
  %gp = getelementptr inbounds [4 x double], ptr @table, i32 0, i32 %pkk
  %B = load double, ptr %gp
  %gm = getelementptr inbounds [4 x double], ptr @mutable, i32 0, i32 %kk
  %C = load double, ptr %gm
  %s = fadd double %A, %B
  %t = fadd double %s, %C
  ret double %t
}

; Rules 1 and 4: a store or a call with side effects is dependent; under a
; dependent branch its block is controlled.
; CHECK-LABEL: Dependence for function 'side_effects' on {%p}:
; CHECK: then (controlled):
; CHECK-NEXT: dependent store double %x, ptr @out, align 8
; CHECK-NEXT: dependent call void @trace(double %x)
; CHECK: join:
@out = internal global double 0.0
declare void @trace(double)
define double @side_effects(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %then, label %join
then:
  store double %x, ptr @out
  call void @trace(double %x)
  br label %join
join:
  ret double %x
}
