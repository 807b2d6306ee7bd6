# Kubernetes' own batch engine, no photonfarm server: pod i renders frame i of one scene
# with the CLI and writes /out/frame-<i>.exr on a shared volume. Kubernetes retries a failed
# index on its own (backoffLimitPerIndex) and the Job is Complete when every index is.
# FRAME_MODE picks what frame i is:
#   camera     pod i renders glTF camera i (--camera i); completions = number of cameras
#   animation  pod i renders the animation at time i / FPS (--frame i --fps FPS, with
#              --animation ANIMATION: -1 plays every animation); completions = frames,
#              e.g. duration (photonfarm info SCENE lists it) x FPS + 1
#
# Edit: SCENE (a file on the scenes volume), FRAME_MODE (and FPS, ANIMATION), completions,
# parallelism (= GPUs you want busy at once), and the render flags in RENDER_FLAGS.
# The scenes volume is filled beforehand (e.g. `kubectl cp` into a pod mounting it).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: photonfarm-scenes
spec:
  accessModes: ["ReadOnlyMany", "ReadWriteMany"]
  resources:
    requests:
      storage: 10Gi
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: photonfarm-frames
spec:
  # Pods of one Job land on different nodes: the frames volume must be ReadWriteMany (NFS, CephFS, EFS...).
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 100Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: photonfarm-render-x
  labels:
    app.kubernetes.io/name: photonfarm-render
    app.kubernetes.io/part-of: photonfarm
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 4
  # Each index is retried on its own up to 3 times; past 2 failed indexes the Job gives up.
  backoffLimitPerIndex: 3
  maxFailedIndexes: 2
  podFailurePolicy:
    rules:
      # A node drain or preemption is not the frame's fault: retry without counting it.
      - action: Ignore
        onPodConditions:
          - type: DisruptionTarget
            status: "True"
      # Exit 2 (bad usage or settings) or 3 (bad scene): retrying the same index cannot help.
      - action: FailIndex
        onExitCodes:
          containerName: render
          operator: In
          values: [2, 3]
  ttlSecondsAfterFinished: 86400
  template:
    metadata:
      labels:
        app.kubernetes.io/name: photonfarm-render
    spec:
      restartPolicy: Never
      automountServiceAccountToken: false
      nodeSelector:
        nvidia.com/gpu.present: "true"
      tolerations:
        - key: nvidia.com/gpu
          operator: Exists
          effect: NoSchedule
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: render
          image: photonfarm-worker
          imagePullPolicy: IfNotPresent
          env:
            # Set by the Job controller too; spelled out so $(JOB_COMPLETION_INDEX) expands below.
            - name: JOB_COMPLETION_INDEX
              valueFrom:
                fieldRef:
                  fieldPath: metadata.annotations['batch.kubernetes.io/job-completion-index']
            - name: SCENE
              value: /scenes/x.glb
            - name: FRAME_MODE
              value: camera
            - name: FPS
              value: "24"
            - name: ANIMATION
              value: "-1"
            - name: RENDER_FLAGS
              value: "--width 1920 --height 1080 --time-limit 1800"
            - name: NVIDIA_DRIVER_CAPABILITIES
              value: graphics,compute,utility
          # Idempotent per index: a finished frame is kept; a retried pod writes a temporary
          # file and renames it, so /out never holds a half-written frame.
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              out="/out/frame-$(JOB_COMPLETION_INDEX).exr"
              if [ -s "$out" ]; then echo "frame $(JOB_COMPLETION_INDEX) already rendered"; exit 0; fi
              tmp="/out/.frame-$(JOB_COMPLETION_INDEX).$HOSTNAME.exr"
              case "$FRAME_MODE" in
                camera) set -- --camera "$(JOB_COMPLETION_INDEX)" ;;
                animation) set -- --frame "$(JOB_COMPLETION_INDEX)" --fps "$FPS" --animation "$ANIMATION" ;;
                *) echo "FRAME_MODE must be camera or animation, not '$FRAME_MODE'" >&2; exit 2 ;;
              esac
              # shellcheck disable=SC2086 # RENDER_FLAGS is a list of flags
              photonfarm render "$SCENE" "$@" -o "$tmp" $RENDER_FLAGS
              mv -f "$tmp" "$out"
          resources:
            requests:
              cpu: "2"
              memory: 4Gi
            limits:
              memory: 16Gi
              nvidia.com/gpu: 1
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: scenes
              mountPath: /scenes
              readOnly: true
            - name: frames
              mountPath: /out
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: scenes
          persistentVolumeClaim:
            claimName: photonfarm-scenes
            readOnly: true
        - name: frames
          persistentVolumeClaim:
            claimName: photonfarm-frames
        - name: tmp
          emptyDir: {}
