# Values fragment for the prometheus-adapter Helm chart (NOT a Kubernetes object; kustomize
# does not apply it). It serves the recorded series photonfarm:work_outstanding (from
# deploy/observability/recording-rules.yaml) as the external metric photonfarm_work_outstanding.
rules:
  external:
    - seriesQuery: 'photonfarm:work_outstanding{namespace!=""}'
      resources:
        overrides:
          namespace: {resource: "namespace"}
      name:
        matches: "^photonfarm:work_outstanding$"
        as: "photonfarm_work_outstanding"
      metricsQuery: 'sum(<<.Series>>{<<.LabelMatchers>>}) by (namespace)'
