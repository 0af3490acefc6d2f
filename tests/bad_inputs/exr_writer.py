import struct
def attr(name, typ, val): return name+b'\0'+typ+b'\0'+struct.pack('<i',len(val))+val
def exr(w, h, pix=None, disp=None, data=None, comp=0, chans=(b'B',b'G',b'R'), ptype=2, version=b'\x02\x00\x00\x00', extra=b'', nlines=None):
    dw = data or (0,0,w-1,h-1)
    dsp = disp or dw
    ch=b''.join(c+b'\0'+struct.pack('<i',ptype)+b'\0\0\0\0'+struct.pack('<ii',1,1) for c in chans)+b'\0'
    hd=b'\x76\x2f\x31\x01'+version
    hd+=attr(b'channels',b'chlist',ch)
    hd+=attr(b'compression',b'compression',bytes([comp]))
    hd+=attr(b'dataWindow',b'box2i',struct.pack('<4i',*dw))
    hd+=attr(b'displayWindow',b'box2i',struct.pack('<4i',*dsp))
    hd+=attr(b'lineOrder',b'lineOrder',b'\0')
    hd+=attr(b'pixelAspectRatio',b'float',struct.pack('<f',1.0))
    hd+=attr(b'screenWindowCenter',b'v2f',struct.pack('<ff',0,0))
    hd+=attr(b'screenWindowWidth',b'float',struct.pack('<f',1.0))
    hd+=extra+b'\0'
    n = h if nlines is None else nlines
    start=len(hd)+8*n
    chunks=b''; offs=[]
    for y in range(h):
        row=b''
        for c in range(len(chans)):
            for x in range(w):
                v = pix(x,y,c) if pix else 0.5+0.01*x+0.02*y+0.1*c
                row+=struct.pack('<f',v)
        offs.append(start+len(chunks))
        chunks+=struct.pack('<ii',dw[1]+y,len(row))+row
    return hd+b''.join(struct.pack('<Q',o) for o in offs[:n])+chunks
