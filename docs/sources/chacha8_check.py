"""An independent ChaCha8 (Bernstein, "ChaCha, a variant of Salsa20", 2008), written apart from
rand_chacha, to pin the Monte Carlo streams of src/montecarlo/draw.rs: run `python3 docs/sources/chacha8_check.py`;
it prints the first three 64-bit words of stream(1, 0, "launch.elevation_deg") and checks
ChaCha20's published zero-key keystream word 0xade0b876.
"""
import hashlib, struct
def rotl(v,c): return ((v<<c)&0xffffffff)|(v>>(32-c))
def qr(x,a,b,c,d):
    x[a]=(x[a]+x[b])&0xffffffff; x[d]=rotl(x[d]^x[a],16)
    x[c]=(x[c]+x[d])&0xffffffff; x[b]=rotl(x[b]^x[c],12)
    x[a]=(x[a]+x[b])&0xffffffff; x[d]=rotl(x[d]^x[a],8)
    x[c]=(x[c]+x[d])&0xffffffff; x[b]=rotl(x[b]^x[c],7)
def block(key, counter, rounds=8):
    const=[0x61707865,0x3320646e,0x79622d32,0x6b206574]
    k=list(struct.unpack('<8I',key))
    st=const+k+[counter&0xffffffff,(counter>>32)&0xffffffff,0,0]
    x=st[:]
    for _ in range(rounds//2):
        qr(x,0,4,8,12);qr(x,1,5,9,13);qr(x,2,6,10,14);qr(x,3,7,11,15)
        qr(x,0,5,10,15);qr(x,1,6,11,12);qr(x,2,7,8,13);qr(x,3,4,9,14)
    return [(x[i]+st[i])&0xffffffff for i in range(16)]
def stream(seed,index,path):
    h=hashlib.sha256(); h.update(b"ascent-montecarlo-v1"); h.update(struct.pack('<Q',seed)); h.update(struct.pack('<Q',index)); h.update(path.encode())
    key=h.digest()
    words=[]
    for c in range(4): words+=block(key,c)
    return words
w=stream(1,0,"launch.elevation_deg")
for i in range(3):
    print(hex(w[2*i] | (w[2*i+1]<<32)))
b=block(bytes(32),0,20)
print('chacha20 zero key first word', hex(b[0]), 'expect 0xade0b876')
