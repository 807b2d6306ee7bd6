# Base + a plain autoscaling/v2 HPA on an External metric (no KEDA). Needs an external-metrics
# API adapter (e.g. prometheus-adapter) serving photonfarm_work_outstanding: see
# prometheus-adapter-rules.yaml beside this file (not applied by kustomize).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../../base
  - hpa.yaml
